// Two cameras with an overlap: one continuous track, and out-of-order frames.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "synthetic.hpp"

namespace skuba::ai::test {
namespace {

// Camera 0 sees x < +0.25 m, camera 1 sees x > -0.25 m: a 0.5 m wide overlap.
constexpr double kOverlapHalfWidthM = 0.25;
bool cam0Sees(double x) { return x < kOverlapHalfWidthM; }
bool cam1Sees(double x) { return x > -kOverlapHalfWidthM; }

Eigen::Vector3d crossing_pose(double t)
{
    return Eigen::Vector3d(-1.5 + 2.0 * t, 0.3 * std::sin(1.5 * t), std::remainder(0.5 * t, 2 * M_PI));
}
Eigen::Vector2d crossing_ball(double t)
{ // rolls at about 1.5 m/s the other way
    return Eigen::Vector2d(1.2 - 1.5 * t + 0.2 * t * t, -0.6);
}

// Frames of both cameras. Camera 1 captures 4 ms after camera 0 and is calibrated
// 2 mm off in x and -2 mm in y.
std::vector<skuba::vision_detection_t> make_crossing_frames(unsigned seed, int n_frames,
                                                            double noise_m = kPosNoiseM,
                                                            double angle_noise_rad = kAngleNoiseRad)
{
    FrameMaker fm(seed, noise_m, angle_noise_rad);
    const Eigen::Vector3d cam1_bias(0.002, -0.002, 0.0);
    std::vector<skuba::vision_detection_t> frames;
    for (int k = 0; k < n_frames; ++k) {
        for (int cam = 0; cam < 2; ++cam) {
            const double t = k * kFrameDtS + (cam == 1 ? 0.004 : 0.0);
            auto f = FrameMaker::frame(t, cam, k);
            const Eigen::Vector3d p = crossing_pose(t);
            const Eigen::Vector2d b = crossing_ball(t);
            const bool sees_robot = cam == 0 ? cam0Sees(p.x()) : cam1Sees(p.x());
            const bool sees_ball = cam == 0 ? cam0Sees(b.x()) : cam1Sees(b.x());
            const Eigen::Vector3d bias = cam == 1 ? cam1_bias : Eigen::Vector3d::Zero();
            if (sees_robot)
                FrameMaker::add_robot(f, Team::Yellow, 2, fm.noisy(p) + bias);
            if (sees_ball)
                FrameMaker::add_ball(f, Eigen::Vector2d(fm.noisy(b) + bias.head<2>()));
            frames.push_back(f);
        }
    }
    return frames;
}

struct CrossingRun {
    double max_err_m = 0.0;  // robot estimate vs truth
    double max_jump_m = 0.0; // largest frame-to-frame change of the robot's error
    double max_ball_jump_m = 0.0;
    long replayed = 0;
    long outliers = 0;
};

// Camera 1's frame is delivered before camera 0's (older) frame every time.
CrossingRun run_crossing(unsigned seed, double noise_m, double angle_noise_rad)
{
    const int n = 90; // 1.5 s: the robot goes from x = -1.5 m to +1.5 m, the ball the other way
    auto frames = make_crossing_frames(seed, n, noise_m, angle_noise_rad);
    for (std::size_t i = 0; i + 1 < frames.size(); i += 2)
        std::swap(frames[i], frames[i + 1]);
    VisionModule vm{Config{}};
    CrossingRun out;
    Eigen::Vector2d prev_err = Eigen::Vector2d::Zero(), prev_ball_err = Eigen::Vector2d::Zero();
    bool have_prev = false;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        vm.add_detection(frames[i]);
        if (i % 2 == 0)
            continue; // evaluate once both cameras of frame k are in
        const WorldState ws = vm.estimate(frames[i].t_capture);
        const int k = static_cast<int>(i / 2);
        if (k < 10)
            continue;
        const RobotEstimate &r = ws.robot(Team::Yellow, 2);
        EXPECT_TRUE(r.present) << "frame " << k;
        EXPECT_TRUE(ws.ball.present) << "frame " << k;
        const Eigen::Vector2d err = r.pose.head<2>() - crossing_pose(ws.t_vision_s).head<2>();
        const Eigen::Vector2d ball_err = ws.ball.pos_m - crossing_ball(ws.t_vision_s);
        out.max_err_m = std::max(out.max_err_m, err.norm());
        if (have_prev) {
            out.max_jump_m = std::max(out.max_jump_m, (err - prev_err).norm());
            out.max_ball_jump_m = std::max(out.max_ball_jump_m, (ball_err - prev_ball_err).norm());
        }
        prev_err = err;
        prev_ball_err = ball_err;
        have_prev = true;
    }
    const WorldState ws = vm.estimate(n * kFrameDtS);
    out.replayed = ws.frames_replayed;
    out.outliers = ws.outliers_rejected;
    return out;
}

TEST(VisionCameras, NoiselessCrossingWith2p8mmCameraOffsetChangesEstimateByBelow2mmPerFrame)
{
    // Without detection noise only the merge itself can make the estimate jump: entering
    // and leaving the overlap the estimate moves by part of the 2.8 mm camera offset.
    const CrossingRun r = run_crossing(31, 1e-9, 1e-9);
    std::printf("noiseless overlap crossing: max robot error %.2f mm, max frame-to-frame error change: "
                "robot %.2f mm, ball %.2f mm\n",
                r.max_err_m * 1e3, r.max_jump_m * 1e3, r.max_ball_jump_m * 1e3);
    EXPECT_LT(r.max_jump_m, 0.002);
    EXPECT_LT(r.max_ball_jump_m, 0.002);
    EXPECT_LT(r.max_err_m, 0.003);
    EXPECT_EQ(r.outliers, 0);
}

TEST(VisionCameras, NoisyCrossingOutOfOrderKeepsOneTrackWithin8mm)
{
    const CrossingRun r = run_crossing(32, kPosNoiseM, kAngleNoiseRad);
    std::printf("noisy overlap crossing: max robot error %.2f mm, max frame-to-frame error change: "
                "robot %.2f mm, ball %.2f mm; frames replayed %ld\n",
                r.max_err_m * 1e3, r.max_jump_m * 1e3, r.max_ball_jump_m * 1e3, r.replayed);
    EXPECT_LT(r.max_err_m, 0.008);
    EXPECT_EQ(r.outliers, 0); // both cameras' detections were accepted by the one track
    EXPECT_GE(r.replayed, 80);
}

TEST(VisionCameras, ShuffledDeliveryWithin50msGivesTheSameEstimateAsCaptureOrder)
{
    auto frames = make_crossing_frames(32, 90);
    VisionModule in_order{Config{}};
    for (const auto &f : frames)
        in_order.add_detection(f);

    // Delivery time = capture time + a random delay of 0..50 ms: cameras interleave.
    std::mt19937 rng(33);
    std::uniform_real_distribution<double> delay(0.0, 0.05);
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t i = 0; i < frames.size(); ++i)
        order.emplace_back(frames[i].t_capture + delay(rng), i);
    std::sort(order.begin(), order.end());
    VisionModule shuffled{Config{}};
    int out_of_order = 0;
    double newest = -1.0;
    for (const auto &[t, i] : order) {
        if (frames[i].t_capture < newest)
            ++out_of_order;
        newest = std::max(newest, frames[i].t_capture);
        shuffled.add_detection(frames[i]);
    }
    ASSERT_GT(out_of_order, 20);

    const double t_end = 90 * kFrameDtS;
    const WorldState a = in_order.estimate(t_end);
    const WorldState b = shuffled.estimate(t_end);
    EXPECT_EQ(b.frames_dropped_too_old, 0);
    EXPECT_EQ(a.t_vision_s, b.t_vision_s);
    ASSERT_TRUE(a.robot(Team::Yellow, 2).present);
    ASSERT_TRUE(b.robot(Team::Yellow, 2).present);
    EXPECT_LT((a.robot(Team::Yellow, 2).pose - b.robot(Team::Yellow, 2).pose).norm(), 1e-9);
    EXPECT_LT((a.robot(Team::Yellow, 2).velocity - b.robot(Team::Yellow, 2).velocity).norm(), 1e-9);
    EXPECT_LT((a.ball.pos_m - b.ball.pos_m).norm(), 1e-9);
}

TEST(VisionCameras, FrameOlderThanReorderWindowIsDroppedAndDuplicateIgnored)
{
    auto frames = make_crossing_frames(34, 30);
    VisionModule vm{Config{}};
    for (const auto &f : frames)
        vm.add_detection(f);
    const WorldState before = vm.estimate(30 * kFrameDtS);
    // A frame from 0.2 s ago (outside the 0.1 s window) with a robot 1 m off.
    auto late = FrameMaker::frame(before.t_vision_s - 0.2, 0, 1000);
    FrameMaker::add_robot(late, Team::Yellow, 2, Eigen::Vector3d(5.0, 5.0, 0.0));
    vm.add_detection(late);
    vm.add_detection(frames.back()); // the same frame again
    const WorldState after = vm.estimate(30 * kFrameDtS);
    EXPECT_EQ(after.frames_dropped_too_old, 1);
    EXPECT_EQ(after.frames_processed, before.frames_processed);
    EXPECT_LT((after.robot(Team::Yellow, 2).pose - before.robot(Team::Yellow, 2).pose).norm(), 1e-12);
}

TEST(VisionCameras, CaptureClockJumpingBack5sRestartsTrackingInsteadOfDroppingFrames)
{
    VisionModule vm{Config{}};
    FrameMaker fm(35);
    for (int k = 0; k < 600; ++k) { // 10 s
        auto f = FrameMaker::frame(k * kFrameDtS, 0, k);
        FrameMaker::add_robot(f, Team::Yellow, 1, fm.noisy(Eigen::Vector3d(1.0, 0.0, 0.0)));
        vm.add_detection(f);
    }
    // The vision system restarts at 5 s with the robot somewhere else.
    for (int k = 0; k < 3; ++k) {
        auto f = FrameMaker::frame(5.0 + k * kFrameDtS, 0, k);
        FrameMaker::add_robot(f, Team::Yellow, 1, fm.noisy(Eigen::Vector3d(-1.0, 0.5, 0.0)));
        vm.add_detection(f);
    }
    const WorldState ws = vm.estimate(5.0 + 2 * kFrameDtS);
    EXPECT_EQ(ws.clock_resets, 1);
    EXPECT_EQ(ws.frames_dropped_too_old, 0);
    ASSERT_TRUE(ws.robot(Team::Yellow, 1).present);
    EXPECT_NEAR(ws.robot(Team::Yellow, 1).pose.x(), -1.0, 0.01);
}

} // namespace
} // namespace skuba::ai::test
