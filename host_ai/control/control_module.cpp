#include "host_ai/control/control_module.hpp"

#include <algorithm>
#include <cmath>

namespace skuba::ai {

using Eigen::Vector2d;

namespace {

Eigen::Matrix2d rotation(double a)
{
    const double c = std::cos(a), s = std::sin(a);
    Eigen::Matrix2d r;
    r << c, -s, s, c;
    return r;
}

} // namespace

const char *to_string(PlannerUsed p)
{
    switch (p) {
    case PlannerUsed::None:
        return "none";
    case PlannerUsed::SubGoal:
        return "sub_goal";
    case PlannerUsed::Errt:
        return "errt";
    }
    return "?";
}

ControlModule::ControlModule(const ControlConfig &config)
    : config_(config), errt_(config.errt), subgoal_(config.subgoal)
{
}

ObstacleMap ControlModule::obstacle_map(const NavigationGoal &goal, const WorldView &world) const
{
    ObstacleMap map(config_.field, config_.field.robot_radius_m + config_.clearance_margin_m);
    for (const Vector2d &r : world.robots_m)
        map.add_robot(r);
    if (goal.avoid_ball && world.ball_m) {
        const double r = goal.ball_clearance_m - map.clearance_m();
        if (r > config_.field.ball_radius_m) {
            map.add_circle(Circle{*world.ball_m, r});
        } else {
            map.add_ball(*world.ball_m);
        }
    }
    map.add_defense_areas(goal.avoid_own_defense_area, goal.avoid_opponent_defense_area);
    return map;
}

RobotCommand ControlModule::step(const State2D &robot, const NavigationGoal &goal, const WorldView &world)
{
    RobotCommand cmd;
    const ObstacleMap map = obstacle_map(goal, world);
    const Vector2d p = robot.pos_m;

    if (config_.planner != PlannerChoice::Errt) {
        cmd.path = subgoal_.plan(map, p, goal.pos_m);
        if (cmd.path.found())
            cmd.planner = PlannerUsed::SubGoal;
    }
    if (!cmd.path.found() && config_.planner != PlannerChoice::SubGoal) {
        cmd.path = errt_.plan(map, p, goal.pos_m);
        if (cmd.path.found())
            cmd.planner = PlannerUsed::Errt;
    }

    const RobotLimits &L = config_.limits;
    Vector2d waypoint = p; // no path: brake to a stop where we are
    Vector2d waypoint_vel = Vector2d::Zero();
    if (cmd.path.found()) {
        const auto &w = cmd.path.waypoints_m;
        waypoint = w[1];
        if (w.size() > 2 && config_.pass_through_fraction > 0.0) {
            const Vector2d in = w[1] - w[0];
            const Vector2d out = w[2] - w[1];
            if (in.norm() > 1e-9 && out.norm() > 1e-9) {
                const double cos_turn = in.normalized().dot(out.normalized());
                double speed =
                    config_.pass_through_fraction * L.max_vel_sideways_m_s * std::max(0.0, cos_turn);
                speed = std::min(speed, std::sqrt(2.0 * L.max_acc_sideways_m_s2 * out.norm()));
                waypoint_vel = out.normalized() * speed;
            }
        }
    }
    cmd.waypoint_m = waypoint;
    cmd.waypoint_vel_m_s = waypoint_vel;
    cmd.reached = (goal.pos_m - p).norm() <= config_.reached_tolerance_m;

    // Robot frame at the current heading: x forward, y left.
    const Eigen::Matrix2d r = rotation(robot.angle_rad);
    State2D s, g;
    s.pos_m = Vector2d::Zero();
    s.vel_m_s = r.transpose() * robot.vel_m_s;
    s.angle_rad = robot.angle_rad;
    s.ang_vel_rad_s = robot.ang_vel_rad_s;
    g.pos_m = r.transpose() * (waypoint - p);
    g.vel_m_s = r.transpose() * waypoint_vel;
    g.angle_rad = goal.angle_rad;
    g.ang_vel_rad_s = 0.0;
    const Limits2D lim{L.max_acc_forward_m_s2, L.max_acc_sideways_m_s2, L.max_vel_forward_m_s,
                       L.max_vel_sideways_m_s, L.max_ang_acc_rad_s2,    L.max_ang_vel_rad_s};
    cmd.trajectory = trajectory_2d(s, g, lim, config_.trajectory);
    const Command2D c = cmd.trajectory.next_command(config_.frame_s);
    cmd.vel_robot_m_s = c.vel_m_s;
    cmd.ang_vel_rad_s = c.ang_vel_rad_s;
    cmd.vel_field_m_s = r * c.vel_m_s;
    return cmd;
}

} // namespace skuba::ai
