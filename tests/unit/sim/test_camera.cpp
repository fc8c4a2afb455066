// Camera model: noise statistics, drops, overlap, frame rate and latency.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/camera.hpp"

namespace skuba::sim {
namespace {

VisionScene scene_with_robot(double x, double y, double theta)
{
    VisionScene s;
    s.ball_m = {-2.0, -1.0, 0.0215};
    s.robots.push_back({Team::Blue, 3, x, y, theta});
    s.robots.push_back({Team::Yellow, 5, 2.0, 1.0, 0.0});
    return s;
}

// Runs the cameras for `seconds` on a 1 ms grid and returns every published frame.
std::vector<skuba::vision_detection_t> run(CameraSystem &cams, VisionScene scene, double seconds)
{
    std::vector<skuba::vision_detection_t> out;
    for (std::int64_t t = 0; t <= static_cast<std::int64_t>(seconds * 1e6); t += 1000) {
        scene.time_us = t;
        for (auto &f : cams.update(scene)) {
            out.push_back(std::move(f));
        }
    }
    return out;
}

TEST(SimCamera, PositionAndAngleNoiseStandardDeviationsMatchTheConfiguredSigmasWithinTenPercent)
{
    CameraConfig cfg;
    cfg.position_sigma_m = 0.002;
    cfg.angle_sigma_rad = 0.01;
    CameraSystem cams(cfg, FieldGeometry{}, 7);
    const auto frames = run(cams, scene_with_robot(-1.5, 0.5, 0.7), 60.0);
    std::vector<double> dx, dy, da;
    for (const auto &f : frames) {
        for (const auto &r : f.robots_blue) {
            dx.push_back(r.x / 1000.0 + 1.5);
            dy.push_back(r.y / 1000.0 - 0.5);
            da.push_back(r.orientation - 0.7);
        }
    }
    ASSERT_GT(dx.size(), 3000u);
    auto stats = [](const std::vector<double> &v) {
        double m = 0.0;
        for (double x : v) {
            m += x;
        }
        m /= static_cast<double>(v.size());
        double s = 0.0;
        for (double x : v) {
            s += (x - m) * (x - m);
        }
        return std::make_pair(m, std::sqrt(s / static_cast<double>(v.size() - 1)));
    };
    const auto [mx, sx] = stats(dx);
    const auto [my, sy] = stats(dy);
    const auto [ma, sa] = stats(da);
    EXPECT_NEAR(sx, 0.002, 0.0002);
    EXPECT_NEAR(sy, 0.002, 0.0002);
    EXPECT_NEAR(sa, 0.01, 0.001);
    // Unbiased: mean within 4 standard errors (float mm rounding is far below that).
    const double n = static_cast<double>(dx.size());
    EXPECT_NEAR(mx, 0.0, 4.0 * 0.002 / std::sqrt(n));
    EXPECT_NEAR(my, 0.0, 4.0 * 0.002 / std::sqrt(n));
    EXPECT_NEAR(ma, 0.0, 4.0 * 0.01 / std::sqrt(n));
}

TEST(SimCamera, DroppedDetectionFractionMatchesTheProbabilityWithinFourStandardErrors)
{
    CameraConfig cfg;
    cfg.drop_probability = 0.2;
    CameraSystem cams(cfg, FieldGeometry{}, 11);
    const auto frames = run(cams, scene_with_robot(-1.5, 0.5, 0.0), 60.0);
    std::size_t cam0_frames = 0;
    std::size_t seen = 0;
    for (const auto &f : frames) {
        if (f.camera_id == 0) {
            ++cam0_frames;
            seen += f.robots_blue.size();
        }
    }
    ASSERT_GT(cam0_frames, 3500u);
    const double drop = 1.0 - static_cast<double>(seen) / static_cast<double>(cam0_frames);
    const double se = std::sqrt(0.2 * 0.8 / static_cast<double>(cam0_frames));
    EXPECT_NEAR(drop, 0.2, 4.0 * se);
}

TEST(SimCamera, BothCamerasReportARobotInTheOverlapAndOnlyOneOutsideIt)
{
    for (const double x : {0.1, -0.2}) {
        CameraSystem cams(CameraConfig{}, FieldGeometry{}, 3);
        const auto frames = run(cams, scene_with_robot(x, 0.0, 0.0), 0.1);
        int cam0 = 0;
        int cam1 = 0;
        for (const auto &f : frames) {
            (f.camera_id == 0 ? cam0 : cam1) += static_cast<int>(f.robots_blue.size());
        }
        EXPECT_GT(cam0, 0) << x;
        EXPECT_GT(cam1, 0) << x;
    }
    CameraSystem far(CameraConfig{}, FieldGeometry{}, 3);
    const auto frames = run(far, scene_with_robot(-3.0, 0.0, 0.0), 0.1);
    for (const auto &f : frames) {
        EXPECT_EQ(f.robots_blue.size(), f.camera_id == 0 ? 1u : 0u);
        EXPECT_EQ(f.robots_yellow.size(), f.camera_id == 1 ? 1u : 0u); // yellow robot at x = +2
    }
}

TEST(SimCamera, FramesComeAt60HzPerCameraAndArriveAfterTheConfiguredLatency)
{
    CameraConfig cfg;
    cfg.latency_s = 0.030;
    CameraSystem cams(cfg, FieldGeometry{}, 5);
    VisionScene scene = scene_with_robot(0.0, 0.0, 0.0);
    int frames_cam0 = 0;
    std::int32_t last_number = -1;
    for (std::int64_t t = 0; t < 2000000; t += 1000) {
        scene.time_us = t;
        for (const auto &f : cams.update(scene)) {
            EXPECT_NEAR(f.t_sent - f.t_capture, 0.030, 1e-9);
            EXPECT_LE(f.utime, t);
            EXPECT_GT(f.utime, t - 1000); // published on the first step it is due
            if (f.camera_id == 0) {
                ++frames_cam0;
                EXPECT_EQ(f.frame_number, last_number + 1);
                last_number = f.frame_number;
            }
        }
    }
    // 2 s at 60 Hz = 120 captures; the last 30 ms of captures are still in flight.
    EXPECT_NEAR(frames_cam0, 118, 1);
}

TEST(SimCamera, LiftedBallIsSeenAlongTheCameraRayProjectedOntoTheCarpet)
{
    CameraConfig cfg;
    cfg.position_sigma_m = 0.0;
    CameraSystem cams(cfg, FieldGeometry{}, 5);
    VisionScene s;
    s.ball_m = {-2.0, -1.0, 1.0215}; // 1 m above its resting height; camera 0 above x = -2.4
    const auto frames = run(cams, s, 0.05);
    ASSERT_FALSE(frames.empty());
    ASSERT_EQ(frames.front().balls.size(), 1u);
    const double scale = (4.0 - 0.0215) / (4.0 - 1.0215);
    EXPECT_NEAR(frames.front().balls[0].x, -2400.0 + 400.0 * scale, 0.01);
    EXPECT_NEAR(frames.front().balls[0].y, -1000.0 * scale, 0.01);
}

TEST(SimCamera, ReportsFieldCoordinatesInMillimetresAndBallOnTheGround)
{
    CameraConfig cfg;
    cfg.position_sigma_m = 0.0;
    cfg.angle_sigma_rad = 0.0;
    CameraSystem cams(cfg, FieldGeometry{}, 5);
    const auto frames = run(cams, scene_with_robot(-1.25, 0.75, 3.0), 0.05);
    ASSERT_FALSE(frames.empty());
    const auto &f = frames.front();
    ASSERT_EQ(f.robots_blue.size(), 1u);
    EXPECT_NEAR(f.robots_blue[0].x, -1250.0, 0.01);
    EXPECT_NEAR(f.robots_blue[0].y, 750.0, 0.01);
    EXPECT_NEAR(f.robots_blue[0].orientation, 3.0, 1e-6);
    EXPECT_EQ(f.robots_blue[0].robot_id, 3);
    ASSERT_EQ(f.balls.size(), 1u);
    // A ball resting on the carpet is reported where it is.
    EXPECT_NEAR(f.balls[0].x, -2000.0, 0.01);
    EXPECT_NEAR(f.balls[0].y, -1000.0, 0.01);
    EXPECT_EQ(f.balls[0].z, 0.0f);
    EXPECT_EQ(f.n_robots_blue, 1);
}

} // namespace
} // namespace skuba::sim
