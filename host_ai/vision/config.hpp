// Parameters of the VisionModule. Every field carries its unit; defaults are for
// SSL-Vision at 60 Hz with about 2 mm / 0.01 rad noise per detection (docs/host_ai_vision.md).
#pragma once

#include "host_ai/vision/world_state.hpp"

namespace skuba::ai {

// Ball on the carpet: a kicked ball slides (kinetic friction, large deceleration) until
// its spin matches its speed, then rolls (rolling resistance, small deceleration).
struct BallModelParams {
    double slide_decel_m_s2 = 4.0; // mu_slide * g on carpet
    double roll_decel_m_s2 = 0.4;  // rolling resistance
    // A solid sphere (I = 2/5 m r^2) kicked without spin starts to roll at 5/7 of its
    // initial speed: v_roll = (5 v0 + 2 r w0) / 7 with w0 = 0.
    double roll_speed_ratio = 5.0 / 7.0;
    // Below this the ball is reported as stopped (it would stop within v^2 / (2 roll_decel),
    // 1.25 cm; a resting ball's velocity estimate is noise of a few cm/s).
    double stop_speed_m_s = 0.1;
};

struct RobotFilterParams {
    double meas_pos_std_m = 0.002;    // per detection
    double meas_angle_std_rad = 0.01; // per detection
    // Without commands: constant velocity with white acceleration noise (spectral
    // density accel_std^2), per axis.
    double accel_std_m_s2 = 1.0;
    double ang_accel_std_rad_s2 = 4.0;
    // With commands (own robots): first-order velocity response to the command plus a
    // smaller white acceleration noise for what the model misses.
    double cmd_accel_std_m_s2 = 0.2;
    double cmd_ang_accel_std_rad_s2 = 1.0;
    double tau_lin_s = 0.10; // time constant of the robot reaching a commanded velocity
    double tau_ang_s = 0.10;
    double cmd_timeout_s = 0.25; // a command older than this is no longer in effect
    // The robot does not follow its commands (blocked, pushed, lifted) when the running
    // mean of the normalised innovation squared (3 dof: mean 3) exceeds this, or when a
    // detection fails the gate: the command model is then not used for cmd_distrust_s.
    double cmd_distrust_nis = 12.0;
    double cmd_distrust_s = 0.5;
    // Initial uncertainty of a new track's velocity.
    double init_vel_std_m_s = 3.0;
    double init_omega_std_rad_s = 10.0;
};

struct BallFilterParams {
    double meas_pos_std_m = 0.002;
    double accel_std_m_s2 = 0.1; // white acceleration noise on top of the ball model
    double init_vel_std_m_s = 4.0;
};

struct GatingParams {
    // A detection is accepted by a track when its squared Mahalanobis distance is below
    // the chi-square bound (3 dof robots, 2 dof ball, 99.9 %), or when it is within the
    // small Euclidean floor (which keeps a track alive through model mismatch).
    double robot_chi2 = 16.27;
    double ball_chi2 = 13.82;
    double robot_min_gate_m = 0.03;
    double robot_min_gate_rad = 0.2;
    double ball_min_gate_m = 0.03;
    // A ball detection closer than this to the centre of a present robot is a
    // misclassification (the ball cannot be inside the robot).
    double ball_robot_exclusion_m = 0.06;
};

struct TrackParams {
    int robot_confirm_detections = 3; // consistent detections to create (or replace) a track
    int ball_confirm_detections = 3;
    double robot_timeout_s = 0.5; // no detection for this long: the track is deleted
    double ball_timeout_s = 1.0;
    double candidate_timeout_s = 0.15; // a candidate without a detection for this long is dropped
    // A ball track (re)created with at least this speed is taken as just kicked: sliding.
    double kick_min_speed_m_s = 0.8;
    // A candidate leaving at kick speed from within this distance of the tracked ball
    // replaces the ball track after kick_confirm_detections already.
    int kick_confirm_detections = 2;
    double kick_max_start_offset_m = 0.2;
};

struct Config {
    Team own_team = Team::Yellow;
    // System latency: own robots (and the ball) are predicted to t_vision + latency_s,
    // the time at which a command computed now takes effect.
    double latency_s = 0.07;
    // Frames may arrive out of capture order between cameras: this much history (capture
    // time) is kept to re-apply frames in order. Older frames are dropped.
    double reorder_window_s = 0.1;
    // Added to every t_capture (maps the vision clock to the AI clock; 0 in simulation).
    double capture_time_offset_s = 0.0;
    RobotFilterParams robot;
    BallFilterParams ball;
    BallModelParams ball_model;
    GatingParams gating;
    TrackParams track;
};

} // namespace skuba::ai
