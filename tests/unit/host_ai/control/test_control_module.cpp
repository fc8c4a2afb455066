#include <gtest/gtest.h>

#include <cmath>

#include "host_ai/control/control_module.hpp"

namespace skuba::ai {
namespace {

using Eigen::Vector2d;

struct SimResult {
    bool reached = false;
    int frames = 0;
    double min_clearance_m = 1e9; // over every frame-to-frame segment (robot radius added)
    double max_forward_m_s = 0.0;
    double max_sideways_m_s = 0.0;
    PlannerUsed first_planner = PlannerUsed::None;
};

// A point robot that follows the commanded robot-frame velocity exactly (rotated with the
// heading at the start of the frame), velocity linear within the frame.
SimResult simulate(ControlModule &cm, State2D robot, const NavigationGoal &goal, const WorldView &world,
                   int max_frames)
{
    SimResult r;
    const double dt = cm.config().frame_s;
    const ObstacleMap map = cm.obstacle_map(goal, world);
    for (int k = 0; k < max_frames; ++k) {
        const RobotCommand c = cm.step(robot, goal, world);
        if (k == 0)
            r.first_planner = c.planner;
        r.max_forward_m_s = std::max(r.max_forward_m_s, std::abs(c.vel_robot_m_s.x()));
        r.max_sideways_m_s = std::max(r.max_sideways_m_s, std::abs(c.vel_robot_m_s.y()));
        const double ca = std::cos(robot.angle_rad), sa = std::sin(robot.angle_rad);
        const Vector2d v_new(ca * c.vel_robot_m_s.x() - sa * c.vel_robot_m_s.y(),
                             sa * c.vel_robot_m_s.x() + ca * c.vel_robot_m_s.y());
        const Vector2d p_old = robot.pos_m;
        robot.pos_m += 0.5 * (robot.vel_m_s + v_new) * dt;
        robot.angle_rad += 0.5 * (robot.ang_vel_rad_s + c.ang_vel_rad_s) * dt;
        robot.vel_m_s = v_new;
        robot.ang_vel_rad_s = c.ang_vel_rad_s;
        for (const Capsule &o : map.capsules()) {
            r.min_clearance_m =
                std::min(r.min_clearance_m, distance_point_segment(o.a_m, p_old, robot.pos_m) - o.radius_m -
                                                cm.config().field.robot_radius_m);
        }
        r.frames = k + 1;
        if ((robot.pos_m - goal.pos_m).norm() < 0.01 && robot.vel_m_s.norm() < 0.05 &&
            std::abs(wrap_angle(robot.angle_rad - goal.angle_rad)) < 0.02) {
            r.reached = true;
            break;
        }
    }
    return r;
}

WorldView wall_of_robots()
{
    WorldView w;
    for (double y = -1.0; y <= 1.01; y += 0.25)
        w.robots_m.push_back({0.0, y});
    return w;
}

TEST(ControlModule, ReachesGoalAroundRobotsWithoutTouchingThemWithin10S)
{
    ControlModule cm;
    State2D robot;
    robot.pos_m = {-2.0, 0.0};
    NavigationGoal goal;
    goal.pos_m = {2.0, 0.3};
    goal.angle_rad = 1.0;
    const SimResult r = simulate(cm, robot, goal, wall_of_robots(), 600);
    EXPECT_TRUE(r.reached) << "frames " << r.frames;
    EXPECT_GT(r.min_clearance_m, 0.0);
}

TEST(ControlModule, CommandsRespectForwardAndSidewaysSpeedLimitsInRobotFrame)
{
    ControlConfig cfg;
    cfg.limits.max_vel_forward_m_s = 2.5;
    cfg.limits.max_vel_sideways_m_s = 1.0;
    ControlModule cm(cfg);
    State2D robot;
    robot.pos_m = {-3.0, -2.0};
    robot.angle_rad = 0.7;
    NavigationGoal goal;
    goal.pos_m = {3.0, 2.0};
    goal.angle_rad = 2.5; // the robot turns while moving: the axes change role
    const SimResult r = simulate(cm, robot, goal, WorldView{}, 900);
    EXPECT_TRUE(r.reached);
    EXPECT_LE(r.max_forward_m_s, 2.5 + 1e-9);
    // A heading change between frames can put up to a frame of acceleration on top.
    EXPECT_LE(r.max_sideways_m_s, 1.0 + cfg.limits.max_acc_forward_m_s2 * cfg.frame_s);
    EXPECT_GT(r.max_forward_m_s, 1.0); // it does use the faster forward direction
}

TEST(ControlModule, AutoUsesSubGoalWhenItFindsAPathAndErrtOtherwise)
{
    State2D robot;
    robot.pos_m = {-2.0, 0.0};
    NavigationGoal goal;
    goal.pos_m = {2.0, 0.0};
    const WorldView w = wall_of_robots();
    ControlModule autom;
    EXPECT_EQ(autom.step(robot, goal, w).planner, PlannerUsed::SubGoal);
    ControlConfig cfg;
    cfg.subgoal.max_depth = 0; // straight lines only: blocked here
    ControlModule fallback(cfg);
    const RobotCommand c = fallback.step(robot, goal, w);
    EXPECT_EQ(c.planner, PlannerUsed::Errt);
    EXPECT_TRUE(c.path.found());
    cfg.planner = PlannerChoice::Errt;
    cfg.subgoal.max_depth = 4;
    ControlModule errt_only(cfg);
    EXPECT_EQ(errt_only.step(robot, goal, w).planner, PlannerUsed::Errt);
}

TEST(ControlModule, NoPathBrakesToAStopAndSaysSo)
{
    ControlConfig cfg;
    cfg.planner = PlannerChoice::SubGoal;
    ControlModule cm(cfg);
    State2D robot;
    robot.pos_m = {0.0, 0.0};
    robot.vel_m_s = {1.0, 0.0};
    NavigationGoal goal;
    goal.pos_m = {4.2, 0.0}; // inside the opponent defence area
    const RobotCommand c = cm.step(robot, goal, WorldView{});
    EXPECT_EQ(c.planner, PlannerUsed::None);
    EXPECT_EQ(c.path.status, PlanStatus::GoalBlocked);
    EXPECT_LT(c.vel_robot_m_s.x(), 1.0); // decelerating
}

TEST(ControlModule, RobotFrameCommandRotatesBackToFieldFrameVelocity)
{
    ControlModule cm;
    State2D robot;
    robot.angle_rad = 1.5707963267948966; // facing +y
    NavigationGoal goal;
    goal.pos_m = {0.0, 2.0};
    goal.angle_rad = robot.angle_rad;
    const RobotCommand c = cm.step(robot, goal, WorldView{});
    EXPECT_GT(c.vel_robot_m_s.x(), 0.0); // forward
    EXPECT_NEAR(c.vel_robot_m_s.y(), 0.0, 1e-9);
    EXPECT_NEAR(c.vel_field_m_s.x(), 0.0, 1e-9);
    EXPECT_NEAR(c.vel_field_m_s.y(), c.vel_robot_m_s.x(), 1e-12);
}

} // namespace
} // namespace skuba::ai
