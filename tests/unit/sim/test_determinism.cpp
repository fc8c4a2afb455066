// Same run seed -> bit-identical results; a different seed -> different noise.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "sim/camera.hpp"
#include "sim/radio_channel.hpp"
#include "sim/world.hpp"

namespace skuba::sim {
namespace {

struct Trace {
    std::vector<double> physics;
    std::vector<std::uint16_t> adc;
    std::vector<float> vision;
    std::vector<std::int64_t> radio;
};

Trace run(std::uint64_t seed)
{
    WorldConfig wc;
    wc.seed = seed;
    World world(wc);
    for (int i = 0; i < 3; ++i) {
        world.add_robot(Team::Blue, i, {-1.0 + i * 0.5, 0.2 * i, 0.3 * i});
        world.add_robot(Team::Yellow, i, {1.0 - i * 0.5, -0.2 * i, 3.0});
    }
    world.place_ball({0.0, 0.0, 0.0215}, {1.5, 0.3, 0.0});
    for (std::size_t r = 0; r < world.robot_count(); ++r) {
        for (unsigned m = 0; m < 4; ++m) {
            world.robot(r).set_motor_command(m, m % 2 ? HAL_DRIVE_FORWARD : HAL_DRIVE_REVERSE,
                                             static_cast<std::uint16_t>(200 + 60 * r + 30 * m));
        }
    }
    CameraConfig cc;
    cc.drop_probability = 0.1;
    CameraSystem cams(cc, wc.field, seed);
    RadioChannelConfig rc;
    rc.loss_probability = 0.2;
    rc.duplicate_probability = 0.1;
    rc.reorder_probability = 0.1;
    rc.jitter_s = 0.002;
    RadioChannel radio(rc, seed, radio_channel_id(0, 1, true));
    Trace t;
    for (int k = 0; k < 500; ++k) {
        world.step();
        if (k % 16 == 0) {
            radio.send(world.time_us(), {static_cast<std::uint8_t>(k)});
        }
        for (const auto &d : radio.receive(world.time_us())) {
            t.radio.push_back(d.time_us * 1000 + static_cast<std::int64_t>(d.sequence));
        }
        for (const auto &f : cams.update(world.vision_scene())) {
            for (const auto &r : f.robots_blue) {
                t.vision.push_back(r.x);
                t.vision.push_back(r.orientation);
            }
            for (const auto &b : f.balls) {
                t.vision.push_back(b.y);
            }
        }
        for (std::size_t r = 0; r < world.robot_count(); ++r) {
            const RobotState s = world.robot_state(r);
            t.physics.insert(t.physics.end(),
                             {s.pose.x_m, s.pose.y_m, s.pose.theta_rad, world.robot(r).wheel_speed_rad_s(0)});
            const RobotSensors &sen = world.robot(r).sensors();
            t.adc.insert(t.adc.end(), sen.adc.begin(), sen.adc.end());
            t.adc.insert(t.adc.end(), sen.encoder.begin(), sen.encoder.end());
        }
        const BallState b = world.ball_state();
        t.physics.insert(t.physics.end(), {b.position_m.x(), b.position_m.y(), b.position_m.z()});
    }
    return t;
}

TEST(SimDeterminism, SameSeedGivesBitIdenticalPhysicsSensorsVisionAndRadio)
{
    const Trace a = run(1234);
    const Trace b = run(1234);
    ASSERT_EQ(a.physics.size(), b.physics.size());
    EXPECT_EQ(0, std::memcmp(a.physics.data(), b.physics.data(), a.physics.size() * sizeof(double)));
    EXPECT_EQ(a.adc, b.adc);
    ASSERT_EQ(a.vision.size(), b.vision.size());
    EXPECT_EQ(0, std::memcmp(a.vision.data(), b.vision.data(), a.vision.size() * sizeof(float)));
    EXPECT_EQ(a.radio, b.radio);
    EXPECT_FALSE(a.vision.empty());
    EXPECT_FALSE(a.radio.empty());
}

TEST(SimDeterminism, DifferentSeedGivesDifferentNoiseButTheSamePhysics)
{
    const Trace a = run(1234);
    const Trace b = run(4321);
    // Noise only enters the sensors, cameras and radio; the rigid-body motion is seeded by nothing.
    ASSERT_EQ(a.physics.size(), b.physics.size());
    EXPECT_EQ(0, std::memcmp(a.physics.data(), b.physics.data(), a.physics.size() * sizeof(double)));
    EXPECT_NE(a.adc, b.adc);
    EXPECT_NE(a.vision, b.vision);
    EXPECT_NE(a.radio, b.radio);
}

} // namespace
} // namespace skuba::sim
