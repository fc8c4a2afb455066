// Skills: the geometry behind each robot task (docs/host_ai.md, "Skills"). Team frame
// (we attack +x), metres, seconds. Pure functions, so that each one can be tested with
// physical expectations.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "host_ai/control/geometry.hpp"

namespace skuba::ai {

// A rolling ball: constant deceleration along its direction, never reversing.
Eigen::Vector2d ball_position_at(const Eigen::Vector2d &ball_m, const Eigen::Vector2d &vel_m_s,
                                 double decel_m_s2, double t_s);
double ball_stop_time_s(const Eigen::Vector2d &vel_m_s, double decel_m_s2);

// Shortest time to move a robot `distance_m` from a speed `v0_m_s` towards the target
// (negative: away from it) with speed and acceleration limits, stopping or not at the end
// (a bang-bang profile; the stop is not required: a robot meets a ball at speed).
double time_to_reach_s(double distance_m, double v0_m_s, double v_max_m_s, double a_max_m_s2);

struct Intercept {
    Eigen::Vector2d ball_m;    // where the ball is when the robot gets there
    Eigen::Vector2d robot_m;   // robot centre: the ball at its front, facing the ball
    double t_s = 0.0;          // from now
    bool ball_stopped = false; // the ball is at rest by then (nothing earlier was reachable)
};

// The earliest point of the ball's predicted path that the robot reaches no later than
// the ball: the robot meets the ball with its front (robot centre `reach_m` further along
// the ball's path), starting from `robot_m` with velocity `robot_vel_m_s`. Checked every
// step_s; when no point on the way is reachable, the ball's rest point.
Intercept earliest_intercept(const Eigen::Vector2d &ball_m, const Eigen::Vector2d &ball_vel_m_s,
                             double decel_m_s2, const Eigen::Vector2d &robot_m,
                             const Eigen::Vector2d &robot_vel_m_s, double v_max_m_s, double a_max_m_s2,
                             double reach_m, double step_s = 0.02);

// Where the ball's predicted path first crosses the line x = line_x: y and time; nullopt
// when it stops before, or moves away from the line.
struct Crossing {
    double y_m;
    double t_s;
};
std::optional<Crossing> crossing_x(const Eigen::Vector2d &ball_m, const Eigen::Vector2d &vel_m_s,
                                   double decel_m_s2, double line_x);

// A chip kick: launch speed for a ball flying at launch_angle_rad that clears an obstacle
// of height obstacle_height_m over [clear_from_m, clear_to_m] from the ball and lands
// before land_before_m; the slowest such speed (landing soonest after the obstacle),
// nullopt when none up to max_speed_m_s (3D speed).
std::optional<double> chip_speed_m_s(double clear_from_m, double clear_to_m, double obstacle_height_m,
                                     double land_before_m, double launch_angle_rad, double max_speed_m_s);
// Ground distance a chip at this speed and angle carries (flat ground).
double chip_carry_m(double speed_m_s, double launch_angle_rad);

// The flat kick speed that makes a ball arrive at `distance_m` at `arrival_speed_m_s`.
double pass_speed_m_s(double distance_m, double arrival_speed_m_s, double decel_m_s2, double max_speed_m_s);

// Behind the ball: where a robot stands to kick the ball towards `dir` (robot centre
// `offset_m` behind the ball). When that spot lies outside the region robot centres may
// use (the run-off area less the robot and the wall gap), the direction is turned towards
// the field, by as little as possible (at most max_turn_rad); nullopt when no direction
// within max_turn_rad works: the ball is against the wall and has to be pulled back.
std::optional<Eigen::Vector2d> reachable_kick_direction(const FieldGeometry &field,
                                                        const MotionMargins &margins,
                                                        const Eigen::Vector2d &ball_m,
                                                        const Eigen::Vector2d &dir, double offset_m,
                                                        double max_turn_rad);
// Into the field from a ball near the boundary: the inward normal of the nearest walls
// (diagonal in a corner), towards the centre when the ball is well inside.
Eigen::Vector2d inward_direction(const FieldGeometry &field, const Eigen::Vector2d &ball_m);

// The point of the ray from `from_m` (inside our defence area, e.g. a point of the goal
// mouth) towards `towards_m` that lies `margin_m` outside our defence area (Side::Left).
Eigen::Vector2d defense_area_exit(const FieldGeometry &field, const Eigen::Vector2d &from_m,
                                  const Eigen::Vector2d &towards_m, double margin_m);

// Moves p out of the defence area on `side` grown by margin_m, to the nearest point
// outside (rectangle or stadium).
Eigen::Vector2d push_out_of_defense_area(const FieldGeometry &field, const Eigen::Vector2d &p, Side side,
                                         double margin_m);

// Crash avoidance: the rules call a crash when two robots of different teams touch with a
// relative speed along the line between them above crash_speed_m_s. Each opponent within
// range_m allows a closing speed of sqrt(c^2 + 2 decel_m_s2 gap), c = crash_speed_m_s less
// margin_m_s, gap = centre distance less contact_distance_m (both radii) less what the
// closing speed covers in latency_s: the speed from which braking at decel_m_s2 touches at
// c. The robot's velocity `vel_m_s` (same frame as the positions) loses just the part
// along each line that exceeds it, given the opponent's own velocity along that line; it
// is never turned into a retreat, and motion sideways or away stays as it was.
struct ClosingSpeedLimit {
    double margin_m_s = 0.5; // below the rule's crash speed at the touch
    double decel_m_s2 = 2.0; // braking assumed in the profile
    double latency_s = 0.05; // command to motion
    double range_m = 5.0;    // centre distance beyond which an opponent is ignored
};
Eigen::Vector2d limit_closing_speed(const Eigen::Vector2d &pos_m, const Eigen::Vector2d &vel_m_s,
                                    const std::vector<Eigen::Vector2d> &others_m,
                                    const std::vector<Eigen::Vector2d> &others_vel_m_s,
                                    double crash_speed_m_s, double contact_distance_m,
                                    const ClosingSpeedLimit &limit);

} // namespace skuba::ai
