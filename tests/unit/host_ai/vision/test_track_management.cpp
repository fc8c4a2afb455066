// Dropped frames, robots leaving and entering, outliers, angle wrap, input conversion.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "synthetic.hpp"

namespace skuba::ai::test {
namespace {

Config opponent_config()
{
    Config cfg;
    cfg.own_team = Team::Blue; // the tracked robots below are yellow: no commands
    return cfg;
}

TEST(VisionTracks, TwentyPercentDropsAnd300msGapKeepTheTrackWithin2cm)
{
    VisionModule vm{opponent_config()};
    FrameMaker fm(41);
    std::bernoulli_distribution drop(0.2);
    double max_err_m = 0.0, max_err_after_gap_m = 0.0;
    int dropped = 0;
    for (int k = 0; k < 600; ++k) {
        const double t = k * kFrameDtS;
        const bool in_gap = t >= 5.0 && t < 5.3;
        auto f = FrameMaker::frame(t, 0, k);
        const Eigen::Vector3d truth = lissajous_pose(t);
        if (!in_gap && !drop(fm.rng())) {
            FrameMaker::add_robot(f, Team::Yellow, 7, fm.noisy(truth));
        } else {
            ++dropped;
        }
        vm.add_detection(f); // an empty frame still advances time
        const WorldState ws = vm.estimate(t);
        if (t < 0.5)
            continue;
        const RobotEstimate &r = ws.robot(Team::Yellow, 7);
        ASSERT_TRUE(r.present) << "t = " << t;
        const double err = (r.pose.head<2>() - truth.head<2>()).norm();
        if (in_gap)
            continue; // predicted through, not checked against a bound
        max_err_m = std::max(max_err_m, err);
        if (t >= 5.3 && t < 5.32) {
            // The first detection after the gap is accepted by the old track (not a new one,
            // which would need 3 detections).
            EXPECT_NEAR(r.last_seen_s, t, 1e-9);
            max_err_after_gap_m = err;
        }
    }
    std::printf("drops: %d of 600 frames dropped, max error %.1f mm, right after the 300 ms gap %.1f mm\n",
                dropped, max_err_m * 1e3, max_err_after_gap_m * 1e3);
    EXPECT_LT(max_err_m, 0.02);
}

TEST(VisionTracks, RobotLeavingIsRemovedAfter0p5sAndNewRobotConfirmedOnThirdFrame)
{
    VisionModule vm{opponent_config()};
    FrameMaker fm(42);
    const Eigen::Vector3d a(1.0, 1.0, 0.0), b(-2.0, -1.0, 1.0);
    int first_present_b = -1;
    for (int k = 0; k < 360; ++k) {
        const double t = k * kFrameDtS;
        auto f = FrameMaker::frame(t, 0, k);
        if (t < 2.0)
            FrameMaker::add_robot(f, Team::Yellow, 1, fm.noisy(a)); // leaves at 2 s
        if (k >= 240)
            FrameMaker::add_robot(f, Team::Blue, 9, fm.noisy(b)); // enters at 4 s
        vm.add_detection(f);
        const WorldState ws = vm.estimate(t);
        const bool a_present = ws.robot(Team::Yellow, 1).present;
        const double a_last_seen_s = 119 * kFrameDtS;
        if (k >= 2 && t - a_last_seen_s < 0.5 - 1e-9) {
            EXPECT_TRUE(a_present) << "t = " << t;
        }
        if (t - a_last_seen_s > 0.5 + 1e-9) {
            EXPECT_FALSE(a_present) << "t = " << t;
        }
        if (first_present_b < 0 && ws.robot(Team::Blue, 9).present)
            first_present_b = k;
    }
    EXPECT_EQ(first_present_b, 240 + 2); // the third consistent detection
}

TEST(VisionTracks, RobotPlacedElsewhereIsFollowedAfterThreeFrames)
{
    VisionModule vm{opponent_config()};
    FrameMaker fm(43);
    for (int k = 0; k < 120; ++k) {
        const double t = k * kFrameDtS;
        auto f = FrameMaker::frame(t, 0, k);
        FrameMaker::add_robot(f, Team::Yellow, 4, fm.noisy(Eigen::Vector3d(k < 60 ? 0.0 : 2.0, 0.0, 0.0)));
        vm.add_detection(f);
        const WorldState ws = vm.estimate(t);
        if (k == 61) {
            EXPECT_NEAR(ws.robot(Team::Yellow, 4).pose.x(), 0.0, 0.01); // 2 detections: not yet
        }
        if (k == 62) {
            EXPECT_NEAR(ws.robot(Team::Yellow, 4).pose.x(), 2.0, 0.01); // the 3rd: replaced
        }
    }
}

TEST(VisionTracks, OneFrameOneMetreJumpAndFlippedOrientationAreRejected)
{
    VisionModule vm{opponent_config()};
    FrameMaker fm(44);
    double max_err_m = 0.0, max_angle_err_rad = 0.0;
    for (int k = 0; k < 300; ++k) {
        const double t = k * kFrameDtS;
        const Eigen::Vector3d truth = lissajous_pose(t);
        Eigen::Vector3d meas = fm.noisy(truth);
        if (k == 150)
            meas.x() += 1.0; // a 1 m jump for one frame
        if (k == 200)
            meas.z() += M_PI; // pattern read backwards for one frame
        auto f = FrameMaker::frame(t, 0, k);
        FrameMaker::add_robot(f, Team::Yellow, 6, meas);
        vm.add_detection(f);
        const WorldState ws = vm.estimate(t);
        if (t < 1.0)
            continue;
        const RobotEstimate &r = ws.robot(Team::Yellow, 6);
        ASSERT_TRUE(r.present);
        max_err_m = std::max(max_err_m, (r.pose.head<2>() - truth.head<2>()).norm());
        max_angle_err_rad = std::max(max_angle_err_rad, std::abs(angle_diff(r.pose.z(), truth.z())));
    }
    const WorldState ws = vm.estimate(300 * kFrameDtS);
    EXPECT_EQ(ws.outliers_rejected, 2);
    EXPECT_LT(max_err_m, 0.01);
    EXPECT_LT(max_angle_err_rad, 0.05);
}

TEST(VisionTracks, SpinningRobotAt4radpsCrossesPlusMinusPiWithAngleErrorBelow0p03rad)
{
    VisionModule vm{opponent_config()};
    FrameMaker fm(45);
    double max_angle_err_rad = 0.0, omega_err2 = 0.0;
    int n = 0;
    for (int k = 0; k < 300; ++k) {
        const double t = k * kFrameDtS;
        const Eigen::Vector3d truth(0.5, -0.5, std::remainder(3.0 + 4.0 * t, 2 * M_PI));
        auto f = FrameMaker::frame(t, 0, k);
        FrameMaker::add_robot(f, Team::Yellow, 0, fm.noisy(truth));
        vm.add_detection(f);
        const WorldState ws = vm.estimate(t);
        if (t < 1.0)
            continue;
        const RobotEstimate &r = ws.robot(Team::Yellow, 0);
        ASSERT_TRUE(r.present);
        EXPECT_LE(std::abs(r.pose.z()), M_PI);
        max_angle_err_rad = std::max(max_angle_err_rad, std::abs(angle_diff(r.pose.z(), truth.z())));
        omega_err2 += (r.velocity.z() - 4.0) * (r.velocity.z() - 4.0);
        ++n;
    }
    EXPECT_LT(max_angle_err_rad, 0.03);
    EXPECT_LT(std::sqrt(omega_err2 / n), 0.4);
}

TEST(VisionTracks, MillimetreDetectionsBecomeMetresAndInvalidOnesAreIgnored)
{
    VisionModule vm{opponent_config()};
    for (int k = 0; k < 5; ++k) {
        auto f = FrameMaker::frame(k * kFrameDtS, 0, k);
        FrameMaker::add_robot(f, Team::Yellow, 3, Eigen::Vector3d(1.0, -0.5, 0.5)); // 1000 mm, -500 mm
        FrameMaker::add_robot(f, Team::Yellow, 16, Eigen::Vector3d(0.0, 0.0, 0.0)); // id out of range
        FrameMaker::add_robot(f, Team::Blue, 2, Eigen::Vector3d(NAN, 0.0, 0.0));    // not finite
        f.n_robots_yellow = 5; // claims more than the vector holds
        vm.add_detection(f);
    }
    const WorldState ws = vm.estimate(5 * kFrameDtS);
    const RobotEstimate &r = ws.robot(Team::Yellow, 3);
    ASSERT_TRUE(r.present);
    EXPECT_NEAR(r.pose.x(), 1.0, 1e-6);
    EXPECT_NEAR(r.pose.y(), -0.5, 1e-6);
    EXPECT_NEAR(r.pose.z(), 0.5, 1e-6);
    EXPECT_FALSE(ws.robot(Team::Blue, 2).present);
    int present = 0;
    for (const auto &team : ws.robots)
        for (const auto &rob : team)
            present += rob.present ? 1 : 0;
    EXPECT_EQ(present, 1);
    // Vision silent for longer than the timeout: nothing is reported present.
    EXPECT_FALSE(vm.estimate(5 * kFrameDtS + 1.0).robot(Team::Yellow, 3).present);
}

} // namespace
} // namespace skuba::ai::test
