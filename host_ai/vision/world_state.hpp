// World state produced by the VisionModule: SI units (m, rad, s), field frame
// (origin at the centre, x along the long axis, counter-clockwise angles).
#pragma once

#include <array>

#include <Eigen/Core>

#include "common/team.hpp"

namespace skuba::ai {

// Pose (x_m, y_m, theta_rad) and twist (vx_m_s, vy_m_s, omega_rad_s), both in the field frame.
struct RobotEstimate {
    bool present = false;                           // a confirmed track that has been seen within the timeout
    Eigen::Vector3d pose = Eigen::Vector3d::Zero(); // at WorldState::t_vision_s
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero(); // field frame, at t_vision_s
    double pos_std_m = 0.0;                             // sqrt of the mean positional variance of the filter
    double last_seen_s = 0.0;                           // capture time of the newest accepted detection
    double confidence = 0.0; // 0..1: 1 = seen in the newest frame, falls to 0 at the timeout
    // Own robots only (and only when present): the state at WorldState::t_predicted_s,
    // propagated across the latency with the commands already sent.
    bool has_prediction = false;
    Eigen::Vector3d predicted_pose = Eigen::Vector3d::Zero();
    Eigen::Vector3d predicted_velocity = Eigen::Vector3d::Zero();
};

enum class BallMotion : int { Stopped = 0, Rolling = 1, Sliding = 2 };

struct BallEstimate {
    bool present = false;
    Eigen::Vector2d pos_m = Eigen::Vector2d::Zero(); // at WorldState::t_vision_s
    Eigen::Vector2d vel_m_s = Eigen::Vector2d::Zero();
    BallMotion motion = BallMotion::Stopped;
    double switch_speed_m_s = 0.0; // speed at which a sliding ball starts rolling
    double pos_std_m = 0.0;
    double last_seen_s = 0.0;
    double confidence = 0.0;
    Eigen::Vector2d predicted_pos_m = Eigen::Vector2d::Zero(); // at t_predicted_s (ball model)
    Eigen::Vector2d predicted_vel_m_s = Eigen::Vector2d::Zero();
    Eigen::Vector2d stop_pos_m = Eigen::Vector2d::Zero(); // where the ball model stops it
    double stop_time_s = 0.0; // absolute time at which it stops (capture time base)
};

struct WorldState {
    double t_s = 0.0;           // the time passed to estimate()
    double t_vision_s = 0.0;    // newest capture time processed: pose/velocity refer to it
    double t_predicted_s = 0.0; // t_vision_s + Config::latency_s: predicted fields refer to it
    Team own_team = Team::Yellow;
    // robots[team][id], team indexed by static_cast<int>(Team).
    std::array<std::array<RobotEstimate, kRobotsPerTeam>, 2> robots{};
    BallEstimate ball;
    // Diagnostics (cumulative since construction).
    long frames_processed = 0;
    long frames_dropped_too_old = 0; // arrived later than the reorder history
    long frames_replayed = 0;        // frames re-applied because an older frame arrived late
    long clock_resets = 0;           // capture time jumped back > 1 s: tracking restarted
    long outliers_rejected = 0;      // detections that failed their track's gate
    long ball_detections_on_robots = 0;

    const RobotEstimate &robot(Team team, int id) const
    {
        return robots[static_cast<std::size_t>(team)][static_cast<std::size_t>(id)];
    }
};

} // namespace skuba::ai
