// SKUBA_SIM_CONTROL: pause, step, teleport, carpet, realism, as a tool would send them.
#include <cmath>
#include <limits>
#include <vector>

#include "common/channels.hpp"
#include "hil_fixture.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/sim_control_t.hpp"

namespace skuba::sim {
namespace {

skuba::sim_control_t no_change()
{
    skuba::sim_control_t m{};
    m.run = skuba::sim_control_t::RUN_KEEP;
    m.carpet = skuba::sim_control_t::CARPET_KEEP;
    return m;
}

TEST(HilSimControl, PauseHoldsSimulatedTimeAndStepAdvancesExactly50msThenPausesAgain)
{
    HilFixture f(quiet_config(1, 0));
    f.sim().advance(0.1);
    skuba::sim_control_t m = no_change();
    m.run = skuba::sim_control_t::RUN_PAUSE;
    f.bus().publish("SKUBA_SIM_CONTROL", m);
    f.sim().advance(0.01); // the message is handled at the next main-board tick
    const double paused_at_s = f.sim().now_s();
    f.sim().advance(1.0);
    EXPECT_DOUBLE_EQ(f.sim().now_s(), paused_at_s);
    m.run = skuba::sim_control_t::RUN_STEP;
    m.step_us = 50000;
    f.sim().control(m);
    for (int k = 0; k < 10; ++k) {
        f.sim().advance(0.02);
    }
    EXPECT_NEAR(f.sim().now_s(), paused_at_s + 0.05, 1e-9);
    EXPECT_TRUE(f.sim().paused());
    m.run = skuba::sim_control_t::RUN_RESUME;
    f.sim().control(m);
    f.sim().advance(0.1);
    EXPECT_NEAR(f.sim().now_s(), paused_at_s + 0.15, 1e-9);
}

TEST(HilSimControl, TeleportPutsTheRobotAndTheBallWhereAskedWithTheirVelocities)
{
    HilFixture f(quiet_config(1, 0));
    f.sim().advance(0.05);
    skuba::sim_control_t m = no_change();
    skuba::sim_robot_placement_t p{};
    p.team = 0;
    p.robot_id = 0;
    p.present = true;
    p.x = 1.5;
    p.y = -1.0;
    p.theta = 1.0;
    m.robots.push_back(p);
    m.n_robots = 1;
    m.place_ball = true;
    m.ball = skuba::sim_ball_placement_t{-2.0, 0.5, 0.0215, 1.0, 0.0, 0.0};
    f.sim().control(m);
    const RobotState s = f.state(Team::Blue, 0);
    EXPECT_NEAR(s.pose.x_m, 1.5, 1e-9);
    EXPECT_NEAR(s.pose.y_m, -1.0, 1e-9);
    EXPECT_NEAR(s.pose.theta_rad, 1.0, 1e-9);
    f.sim().advance(0.5);
    const BallState b = f.sim().world().ball_state();
    // Placed at 1 m/s without spin, the ball slides until it rolls at 5/7 of that, then
    // rolls on: 0.3 to 0.4 m in 0.5 s (0.5 m if it kept 1 m/s).
    EXPECT_GT(b.position_m.x(), -2.0 + 0.25);
    EXPECT_LT(b.position_m.x(), -2.0 + 0.45);
}

TEST(HilSimControl, ACarpetChangeSwitchesTheFrictionAndRealismTurnsVisionNoiseOn)
{
    HilFixture f(quiet_config(1, 0));
    skuba::sim_control_t m = no_change();
    m.carpet = 0;
    f.sim().control(m);
    EXPECT_EQ(f.sim().world().carpet_index(), 0);
    // Quiet vision: the robot at rest is seen at the same place in every frame; with
    // 2 mm noise switched on it is not.
    std::vector<double> xs;
    f.bus().subscribe<skuba::vision_detection_t>("SKUBA_VISION", [&](const skuba::vision_detection_t &v) {
        for (const auto &r : v.robots_blue) {
            xs.push_back(r.x);
        }
    });
    f.sim().advance(0.2);
    ASSERT_GT(xs.size(), 5u);
    for (double x : xs) {
        EXPECT_DOUBLE_EQ(x, xs.front());
    }
    m.carpet = skuba::sim_control_t::CARPET_KEEP;
    m.set_realism = true;
    m.realism.vision_position_sigma_m = 0.002;
    m.realism.vision_angle_sigma_rad = 0.01;
    m.realism.vision_latency_s = 0.02;
    f.sim().control(m);
    xs.clear();
    f.sim().advance(0.5);
    ASSERT_GT(xs.size(), 20u);
    double sum = 0.0, sum2 = 0.0;
    for (double x : xs) {
        sum += x;
        sum2 += x * x;
    }
    const double mean = sum / xs.size();
    const double sigma_mm = std::sqrt(sum2 / xs.size() - mean * mean);
    EXPECT_GT(sigma_mm, 1.0); // about 2 mm
    EXPECT_LT(sigma_mm, 3.5);
}

// Hostile messages on the simulator's inputs: each is counted and dropped, the run goes on.
TEST(HilSimControl, AHostileRadioFrameWithLengthMinusOneIsCountedAsUndecodableAndTheRunGoesOn)
{
    HilFixture f(quiet_config(1, 0));
    // radio_frame_t: fingerprint, utime, team, robot_id, direction, sequence, length = -1.
    skuba::radio_frame_t frame{};
    frame.length = 0;
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(frame.getEncodedSize()));
    frame.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    bytes[bytes.size() - 2] = 0xFF; // the int16 length, big-endian
    bytes[bytes.size() - 1] = 0xFF;
    f.bus().publish_raw(channel::radio_command(Team::Blue), bytes.data(), bytes.size());
    // A consistent frame that is longer than any radio carries.
    skuba::radio_frame_t big{};
    big.direction = skuba::radio_frame_t::DIR_HOST_TO_ROBOT;
    big.payload.assign(4096, 0xA5);
    big.length = static_cast<std::int16_t>(big.payload.size());
    f.bus().publish(channel::radio_command(Team::Blue), big);
    f.sim().advance(0.1);
    EXPECT_EQ(f.bus().undecodable(), 1u);
    EXPECT_EQ(f.sim().stats().commands_rejected, 1u);
    EXPECT_NEAR(f.sim().now_s(), 0.1, 0.002);
}

TEST(HilSimControl, ASimControlWithMinusOneRobotsIsDroppedAndNonFinitePlacementsAreRefused)
{
    HilFixture f(quiet_config(1, 0));
    f.sim().advance(0.05);
    skuba::sim_control_t m = no_change();
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    // n_robots follows the 8-byte fingerprint, utime (8), run (1) and step_us (4).
    bytes[8 + 8 + 1 + 4] = 0xFF;
    bytes[8 + 8 + 1 + 4 + 1] = 0xFF;
    f.bus().publish_raw(channel::kSimControl, bytes.data(), bytes.size());
    const RobotState before = f.state(Team::Blue, 0);
    m.place_ball = true;
    m.ball = skuba::sim_ball_placement_t{std::nan(""), 0.0, 0.0215, 0.0, 0.0, 0.0};
    skuba::sim_robot_placement_t p{};
    p.team = 0;
    p.robot_id = 0;
    p.present = true;
    p.x = std::numeric_limits<double>::infinity();
    m.robots.push_back(p);
    p.team = 7; // no such team
    p.x = 0.0;
    m.robots.push_back(p);
    m.n_robots = 2;
    m.carpet = 9;
    f.sim().control(m);
    f.sim().advance(0.05);
    EXPECT_EQ(f.bus().undecodable(), 1u);
    EXPECT_EQ(f.sim().stats().controls_rejected, 4u); // ball, two robots, carpet
    const RobotState after = f.state(Team::Blue, 0);
    EXPECT_LT(std::hypot(after.pose.x_m - before.pose.x_m, after.pose.y_m - before.pose.y_m), 0.01);
    EXPECT_TRUE(std::isfinite(f.sim().world().ball_state().position_m.x()));
}

} // namespace
} // namespace skuba::sim
