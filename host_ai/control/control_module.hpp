// ControlModule: plans a path for one robot (Sub-Goal or ERRT) and turns it into the
// velocity command for the next frame with Trajectory_2D towards the next waypoint.
//
// Frames: inputs are in the field frame. The trajectory is computed in the robot frame at
// the current heading (x forward, y left), so that the forward and sideways limits apply
// to their own axes; the command is the robot-frame velocity at the end of the next frame
// (what the radio sends), also given rotated back into the field frame. It is recomputed
// every frame, so the heading change during a move is followed frame by frame.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "host_ai/control/geometry.hpp"
#include "host_ai/control/planners.hpp"
#include "host_ai/control/trajectory_2d.hpp"

namespace skuba::ai {

enum class PlannerChoice {
    Auto,    // Sub-Goal when it finds a path, ERRT otherwise
    SubGoal, // Sub-Goal only
    Errt,    // ERRT only
};

enum class PlannerUsed { None, SubGoal, Errt };

const char *to_string(PlannerUsed p);

struct RobotLimits {
    double max_acc_forward_m_s2 = 3.0;
    double max_acc_sideways_m_s2 = 2.0;
    double max_vel_forward_m_s = 2.5;
    double max_vel_sideways_m_s = 1.6;
    double max_ang_acc_rad_s2 = 20.0;
    double max_ang_vel_rad_s = 6.0;
};

struct ControlConfig {
    FieldGeometry field;
    RobotLimits limits;
    double frame_s = 1.0 / 60.0;
    PlannerChoice planner = PlannerChoice::Auto;
    ErrtConfig errt;
    SubGoalConfig subgoal;
    double clearance_margin_m = 0.02; // kept beyond the robot radius
    // Pass-through speed at intermediate waypoints, as a fraction of the sideways speed
    // limit, scaled by cos(turn angle) and by what still allows stopping on the next
    // segment. 0 stops at every waypoint.
    double pass_through_fraction = 0.5;
    double reached_tolerance_m = 0.01;
    Trajectory2DOptions trajectory;
};

struct NavigationGoal {
    Eigen::Vector2d pos_m = Eigen::Vector2d::Zero();
    double angle_rad = 0.0;
    bool avoid_ball = false;
    // With avoid_ball: the distance from the ball's centre to the robot's centre to keep
    // (e.g. 0.5 m plus a margin during STOP). Values below robot + ball radius + margin
    // leave the ball a circle of its own radius.
    double ball_clearance_m = 0.0;
    bool avoid_own_defense_area = true;
    bool avoid_opponent_defense_area = true;
};

// What the robot must avoid besides the field: the other robots (both teams) and the ball.
struct WorldView {
    std::vector<Eigen::Vector2d> robots_m;
    std::optional<Eigen::Vector2d> ball_m;
};

struct RobotCommand {
    Eigen::Vector2d vel_robot_m_s = Eigen::Vector2d::Zero(); // to send (x forward, y left)
    double ang_vel_rad_s = 0.0;
    Eigen::Vector2d vel_field_m_s = Eigen::Vector2d::Zero();
    PlannerUsed planner = PlannerUsed::None;
    PlanResult path;         // field frame, start first
    Trajectory2D trajectory; // robot frame, towards the next waypoint
    Eigen::Vector2d waypoint_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d waypoint_vel_m_s = Eigen::Vector2d::Zero(); // field frame pass-through
    bool reached = false;                                       // at the goal (position within tolerance)
};

class ControlModule {
public:
    explicit ControlModule(const ControlConfig &config = {});

    // One frame for one robot. `robot` is the (predicted) field-frame state.
    RobotCommand step(const State2D &robot, const NavigationGoal &goal, const WorldView &world);

    // The obstacle map step() plans in (for tests and tools).
    ObstacleMap obstacle_map(const NavigationGoal &goal, const WorldView &world) const;
    const ControlConfig &config() const { return config_; }

private:
    ControlConfig config_;
    ErrtPlanner errt_;
    SubGoalPlanner subgoal_;
};

} // namespace skuba::ai
