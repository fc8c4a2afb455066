// Trajectory_2D: two synchronised 1D bang-bang profiles plus a rotation profile
// (corrected Trajectory_2D of the Skuba 2011 ETDP, see docs/host_ai_control.md).
//
// Translation: the acceleration and velocity limits are split between the axes as
//   A_x = A_x,max * sin(alpha), A_y = A_y,max * cos(alpha)   (same for V)
// and alpha in (0, pi/2) is searched until both axes' time-optimal profiles take the same
// time (the paper bisects alpha; here log(t_x / t_y), nearly linear in log tan(alpha), is
// solved by a safeguarded secant / regula falsi from a rest-to-rest first guess). With
// different x and y maxima the split is an ellipse: the caller expresses the states in the
// robot frame (x forward) and passes the forward and sideways limits.
//
// Each axis time is non-increasing in alpha (y: non-decreasing), but with nonzero final
// velocities it can jump (erratum 7: e.g. when the direct ramp to v1 no longer fits and the
// profile has to turn round), so no alpha may give equal *minimum* times. A slower profile on
// the faster axis still synchronises: for a fixed split, the durations in which an axis can
// reach its end state exactly are one or two intervals in closed form
// (arrival_times_1d), and the earliest duration both axes can hit is taken, the faster axis
// running the fixed-duration profile (trajectory_1d_fixed_time). That always exists while
// the final velocity is inside the velocity ellipse (both sets are unbounded above), so
// the fallbacks below are for the degenerate rest; `sync` says which case applied.
//
// Rotation: the angle error is wrapped to (-pi, pi]; the angular profile starts at the
// start's angular *velocity* and ends at the goal's (erratum 7), and its acceleration
// limit is the smallest factor in [min_rot_acc_factor, 1] of the maximum that still ends
// within the translation time (the paper's 0.1-step search): in closed form on the branch of
// the 1D profile (direction, triangle or cruise) where the profile there is on that branch,
// else a bisection.
#pragma once

#include <Eigen/Core>

#include "common/constants.hpp"
#include "host_ai/control/trajectory_1d.hpp"

namespace skuba::ai {

struct State2D {
    Eigen::Vector2d pos_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d vel_m_s = Eigen::Vector2d::Zero();
    double angle_rad = 0.0;
    double ang_vel_rad_s = 0.0;
};

// Limits along the axes of the frame the states are expressed in (x = robot forward when
// the caller works in the robot frame).
struct Limits2D {
    double max_acc_x_m_s2 = 3.0;
    double max_acc_y_m_s2 = 3.0;
    double max_vel_x_m_s = 2.0;
    double max_vel_y_m_s = 2.0;
    double max_ang_acc_rad_s2 = 20.0;
    double max_ang_vel_rad_s = 6.0;

    static Limits2D isotropic(double acc_m_s2, double vel_m_s, double ang_acc_rad_s2, double ang_vel_rad_s)
    {
        return Limits2D{acc_m_s2, acc_m_s2, vel_m_s, vel_m_s, ang_acc_rad_s2, ang_vel_rad_s};
    }
};

enum class SyncFallback {
    // Default: when the minimum times cannot be equalised, the faster axis runs a slower
    // profile that arrives with the slower one (earliest common arrival time).
    SlowFasterAxis,
    // Scale both final velocities down (factors 1/2, then 0) until the minimum times
    // synchronise (the behaviour before the arrival-time sets; for comparison).
    ReduceFinalVelocity,
    // Keep each axis time-optimal at the split the search ended with: both axes reach
    // their end states exactly, but at different times.
    KeepAxesIndependent,
};

enum class SyncStatus {
    Synchronised,                 // minimum times equal within the tolerance
    SynchronisedSlowedAxis,       // the faster axis runs a slower profile: both arrive
                                  // exactly together (x_slowed / y_slowed say which)
    FallbackReducedFinalVelocity, // synchronised after scaling the final velocity down
    Unsynchronised,               // axes arrive at different times (KeepAxesIndependent,
                                  // or nothing synchronised)
};

const char *to_string(SyncStatus s);

struct Trajectory2DOptions {
    int max_iterations = 24;        // search bound (each step costs two 1D time solves)
    double sync_tolerance_s = 1e-3; // |t_x - t_y| accepted as synchronised
    SyncFallback fallback = SyncFallback::SlowFasterAxis;
    double min_rot_acc_factor = 0.1; // paper: factor from 0.1 to 1.0
    int rot_iterations = 5;          // bisection steps of the rotation factor where the
                                     // closed form does not apply
};

struct Command2D {
    Eigen::Vector2d acc_m_s2 = Eigen::Vector2d::Zero(); // mean acceleration over the frame
    Eigen::Vector2d vel_m_s = Eigen::Vector2d::Zero();  // velocity at the end of the frame
    double ang_acc_rad_s2 = 0.0;
    double ang_vel_rad_s = 0.0;
};

struct Trajectory2D {
    State2D start;
    Profile1D x, y, rot;                     // rot: from angle 0 to the wrapped angle error
    double split_sin = 0.0, split_cos = 1.0; // the split: sin(alpha), cos(alpha)
    double alpha_rad() const;                // atan2(split_sin, split_cos)
    double translation_time_s = 0.0;         // max(t_x, t_y)
    double total_time_s = 0.0;               // max(translation, rotation)
    SyncStatus sync = SyncStatus::Synchronised;
    int iterations = 0;                      // search steps used (all attempts)
    bool x_slowed = false, y_slowed = false; // axis runs a fixed-duration (slower) profile
    double final_vel_scale = 1.0;            // < 1 when the fallback reduced the final velocity
    bool final_velocity_clamped = false;     // |v1| exceeded the limits and was scaled down
    double rot_acc_factor = 1.0;
    bool rotation_fits = true; // rotation ends within the translation time

    State2D state_at(double t_s) const;
    // Mean accelerations over [0, frame_s] and the velocities at frame_s.
    Command2D next_command(double frame_s) const;
};

// Throws std::invalid_argument for non-positive or non-finite limits.
Trajectory2D trajectory_2d(const State2D &start, const State2D &goal, const Limits2D &limits,
                           const Trajectory2DOptions &options = {});

} // namespace skuba::ai
