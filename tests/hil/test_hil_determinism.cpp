// Determinism of the whole loop with noise on (camera noise, ADC noise, radio loss,
// duplication and reordering): the same seed gives bit-identical trajectories of the
// robot and the ball and byte-identical vision messages; another seed gives other
// vision noise.
#include <cstdio>
#include <cstring>
#include <vector>

#include "hil_rig.hpp"
#include "skuba/vision_detection_t.hpp"

namespace skuba::sim {
namespace {

struct Recording {
    std::vector<double> trajectory; // per physics step: robot pose and twist, ball position and velocity
    std::vector<std::vector<std::uint8_t>> vision; // SKUBA_VISION messages as published
    std::size_t feedback_frames = 0;
    std::uint64_t radio_lost = 0;
};

Recording drive(std::uint64_t seed)
{
    SimulationConfig cfg; // default camera noise (2 mm, 0.01 rad) and ADC noise (1 count)
    cfg.robots_blue = 1;
    cfg.robots_yellow = 0;
    cfg.world.seed = seed;
    cfg.radio.loss_probability = 0.1;
    cfg.radio.duplicate_probability = 0.05;
    cfg.radio.reorder_probability = 0.05;
    cfg.radio.jitter_s = 0.002;
    HilRig rig(cfg);
    rig.place(Pose2d{-1.0, 0.1, 0.0});
    rig.world().place_ball({0.0, 0.0, rig.world().config().ball.radius_m});
    Recording run;
    rig.bus().subscribe_raw("SKUBA_VISION", [&](const void *data, std::size_t len) {
        const auto *b = static_cast<const std::uint8_t *>(data);
        run.vision.emplace_back(b, b + len);
    });
    // Drive into the ball with the dribbler on, then turn with it.
    rig.command = [](double t) {
        ai::RadioCommand c;
        c.vx_m_s = t < 1.5 ? 1.0 : 0.5;
        c.omega_rad_s = t < 1.5 ? 0.0 : 2.0;
        c.dribbler_rpm = 8000;
        return std::optional<ai::RadioCommand>(c);
    };
    rig.on_physics = [&](double) {
        const RobotState s = rig.state();
        const BallState b = rig.world().ball_state();
        for (double v : {s.pose.x_m, s.pose.y_m, s.pose.theta_rad, s.velocity.vx_m_s, s.velocity.vy_m_s,
                         s.velocity.omega_rad_s, b.position_m.x(), b.position_m.y(), b.position_m.z(),
                         b.velocity_m_s.x(), b.velocity_m_s.y(), b.velocity_m_s.z()}) {
            run.trajectory.push_back(v);
        }
    };
    rig.advance(3.0);
    run.feedback_frames = rig.feedback().size();
    run.radio_lost = rig.sim().stats().radio_to_robot_lost + rig.sim().stats().radio_to_host_lost;
    const RobotState s = rig.state();
    const BallState b = rig.world().ball_state();
    std::printf(
        "seed %llu: robot at (%.4f, %.4f, %.4f), ball at (%.4f, %.4f), %zu vision messages, %zu feedback "
        "frames, %llu radio frames lost\n",
        static_cast<unsigned long long>(seed), s.pose.x_m, s.pose.y_m, s.pose.theta_rad, b.position_m.x(),
        b.position_m.y(), run.vision.size(), run.feedback_frames,
        static_cast<unsigned long long>(run.radio_lost));
    return run;
}

bool bit_identical(const std::vector<double> &a, const std::vector<double> &b)
{
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(HilDeterminism, SameSeedGivesBitIdenticalTrajectoriesAndVisionOver3SecondsAndAnotherSeedOtherVisionNoise)
{
    const Recording a = drive(7);
    const Recording b = drive(7);
    const Recording c = drive(8);

    ASSERT_GE(a.trajectory.size(), 1800u * 12u); // 3 s of physics steps, at least one per 600 Hz tick
    EXPECT_TRUE(bit_identical(a.trajectory, b.trajectory));
    EXPECT_EQ(a.vision, b.vision);
    EXPECT_EQ(a.feedback_frames, b.feedback_frames);
    EXPECT_EQ(a.radio_lost, b.radio_lost);
    // The run did something: the robot moved, the radio lost frames, the cameras saw it.
    EXPECT_GT(a.radio_lost, 0u);
    EXPECT_GE(a.vision.size(), 2u * 60u * 3u - 4u); // 2 cameras at 60 Hz
    EXPECT_GT(a.trajectory[a.trajectory.size() - 12], -1.0 + 0.5);

    // Another seed: other noise on every vision message that carries a detection (a
    // camera that sees nothing publishes the same empty frame whatever the seed).
    ASSERT_EQ(c.vision.size(), a.vision.size());
    std::size_t with_detections = 0, differing = 0;
    for (std::size_t i = 0; i < a.vision.size(); ++i) {
        skuba::vision_detection_t m;
        ASSERT_GE(m.decode(a.vision[i].data(), 0, static_cast<int>(a.vision[i].size())), 0);
        if (m.n_balls + m.n_robots_blue + m.n_robots_yellow > 0) {
            ++with_detections;
            differing += a.vision[i] != c.vision[i];
        }
    }
    std::printf("%zu of the %zu vision messages with detections (of %zu) differ between seeds 7 and 8\n",
                differing, with_detections, a.vision.size());
    EXPECT_GT(with_detections, a.vision.size() / 2);
    EXPECT_EQ(differing, with_detections);
    EXPECT_FALSE(bit_identical(a.trajectory, c.trajectory)); // radio loss and ADC noise differ too
}

} // namespace
} // namespace skuba::sim
