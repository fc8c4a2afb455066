// Internal: the multi-target tracker the VisionModule replays frames through. A value
// type, so that a copy taken before a frame is a complete snapshot (out-of-order frames
// are handled by restoring the snapshot and re-applying the frames in capture order).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "host_ai/vision/ball_filter.hpp"
#include "host_ai/vision/config.hpp"
#include "host_ai/vision/robot_filter.hpp"

namespace skuba::ai::detail {

struct RobotDetection {
    int id = 0;
    RobotMeas z = RobotMeas::Zero(); // x_m, y_m, theta_rad
    double confidence = 0.0;
};

struct BallDetection {
    Eigen::Vector2d pos_m = Eigen::Vector2d::Zero();
    double confidence = 0.0;
};

// One camera frame in SI units.
struct Frame {
    double t_s = 0.0; // capture time (plus Config::capture_time_offset_s)
    int camera_id = 0;
    int frame_number = 0;
    std::array<std::vector<RobotDetection>, 2> robots; // indexed by Team
    std::vector<BallDetection> balls;
};

using OwnCommands = std::array<CommandHistory, kRobotsPerTeam>;

struct RobotCandidate {
    RobotFilter filter;
    int hits = 0;         // detections at distinct capture times
    double first_s = 0.0; // capture time of the first detection
};

struct RobotSlot {
    std::optional<RobotFilter> track;
    std::optional<RobotCandidate> candidate;
};

struct BallCandidate {
    BallFilter filter;
    int hits = 0;
    double first_s = 0.0;
    Eigen::Vector2d first_pos_m = Eigen::Vector2d::Zero();
};

struct TrackerCounters {
    long outliers_rejected = 0;
    long ball_detections_on_robots = 0;
};

class Tracker {
public:
    static constexpr int kBallCandidates = 4;

    void apply(const Frame &frame, const Config &cfg, const OwnCommands &own_commands);

    std::array<std::array<RobotSlot, kRobotsPerTeam>, 2> robots{};
    std::optional<BallFilter> ball;
    std::array<std::optional<BallCandidate>, kBallCandidates> ball_candidates{};
    bool has_time = false;
    double t_latest_s = 0.0; // newest capture time applied
    TrackerCounters counters;

private:
    void apply_robots(Team team, const std::vector<RobotDetection> &dets, double t_s, const Config &cfg,
                      const OwnCommands &own_commands);
    void apply_ball(const std::vector<BallDetection> &dets, double t_s, const Config &cfg);
    void expire(double t_s, const Config &cfg);
};

} // namespace skuba::ai::detail
