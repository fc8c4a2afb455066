// ControlModule: plans a path for one robot (Sub-Goal or ERRT) and turns it into the
// velocity command for the next frame with Trajectory_2D towards the next waypoint.
//
// A start inside an obstacle's clearance first leaves it straight to the nearest free
// point. Motion that never gives up: a goal inside an obstacle (another robot, the ball's
// clearance, a defence area, outside the boundary) is replaced by the nearest free point;
// when Sub-Goal finds no path, ERRT runs; when ERRT does not reach the goal either, the
// robot follows ERRT's path to the tree node nearest to the goal. The path is checked
// against the predicted motion of the other robots (constant velocity over
// prediction_horizon_s) and re-planned around the space a robot it would meet sweeps
// until prediction_after_s past the meeting.
// A previous path that is still free and not much longer than the new one is kept, so
// that the robot does not flip between the sides of an obstacle from frame to frame.
// Plan reuse: when Sub-Goal fails, the path ERRT gave in an earlier frame (its goal still
// within errt_reuse_goal_shift_m) is followed again while it is free in this frame's map
// (and, through the re-plan around a robot the path would meet, against the predicted
// motion), for a bounded number of frames; only then, or when it is blocked, does ERRT
// grow its trees again. An unreachable goal's answer (the path to the point nearest to it)
// is kept the same way.
//
// Frames: inputs are in the field frame. The trajectory is computed in the robot frame at
// the current heading (x forward, y left), so that the forward and sideways limits apply
// to their own axes; the command is the robot-frame velocity at the end of the next frame
// (what the radio sends), also given rotated back into the field frame. It is recomputed
// every frame, so the heading change during a move is followed frame by frame.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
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

enum class PlannerUsed {
    None, // no path at all: the robot brakes where it is
    SubGoal,
    Errt,
    ErrtPartial, // ERRT's path towards the goal, short of it
};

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
    MotionMargins margins; // shared with the strategy (StrategyConfig::margins)
    // Pass-through speed at intermediate waypoints, as a fraction of the sideways speed
    // limit, scaled by cos(turn angle) and by what still allows stopping on the next
    // segment. 0 stops at every waypoint.
    double pass_through_fraction = 0.5;
    double reached_tolerance_m = 0.01;
    Trajectory2DOptions trajectory;
    // Stable plans: the previous path (its goal within keep_goal_shift_m of the new one)
    // is kept while it is free and at most keep_path_ratio times (plus keep_path_extra_m)
    // as long as the new plan.
    double keep_path_ratio = 1.3;
    double keep_path_extra_m = 0.15;
    double keep_goal_shift_m = 0.25;
    double keep_path_gap_m = 0.03; // the kept path's next segment keeps this beyond the clearance
    // Predicted motion of the other robots: the path is checked at prediction_step_s
    // intervals up to prediction_horizon_s, robots moving slower than
    // prediction_min_speed_m_s count as standing.
    double prediction_horizon_s = 1.0;
    double prediction_step_s = 0.05;
    double prediction_min_speed_m_s = 0.2;
    double prediction_after_s = 0.4; // the swept space reaches this far past the meeting
    // A start inside an obstacle's clearance: the path first leaves to the nearest free
    // point when it is at most this far.
    double escape_max_m = 0.5;
    // ...unless it is in by at most this: then the obstacle shrinks to just short of the
    // start for this frame (it cannot creep further in: deeper is left first).
    double shallow_intrusion_m = 0.03;
    // A blocked goal moves to the nearest free point and this much further out (when free).
    double moved_goal_gap_m = 0.05;
    // An unreachable goal (ERRT ended short of it last frame, the goal within
    // keep_goal_shift_m): a re-plan grows at most errt_retry_nodes nodes, and the full
    // ErrtConfig::max_nodes again at every errt_full_every-th re-plan; the previous frame's
    // partial path is kept while it is free and ends nearer to the goal than the new one.
    // A goal is known to be unreachable for errt_unreachable_memory_frames frames after
    // ERRT last planned it, whatever the frames between used.
    int errt_retry_nodes = 300;
    int errt_full_every = 4;
    int errt_unreachable_memory_frames = 120;
    // Plan reuse (when Sub-Goal fails): the kept ERRT path, its waypoints already passed
    // dropped and its last one moved to the new goal, is followed while its goal is within
    // errt_reuse_goal_shift_m of the new one, the start and every segment are free in this
    // frame's map (a robot that drifted into a clearance re-plans); for at most errt_reuse_frames
    // frames after ERRT planned it. The answer for a goal known to be unreachable (the path
    // to the point nearest to it, whose end stays where ERRT's tree got) the same way, for
    // errt_reuse_unreachable_frames frames after ERRT planned it. 0 frames: ERRT every time.
    double errt_reuse_goal_shift_m = 0.1;
    int errt_reuse_frames = 30;
    int errt_reuse_unreachable_frames = 60;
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
    // Further regions to keep out of (e.g. the corridor between the ball and its
    // placement position), robot centre by the planner's clearance.
    std::vector<Capsule> keep_out;
    // The opponent defence area grown by this (the rules' distance during stoppages).
    double opponent_defense_extra_m = 0.0;
};

// What the robot must avoid besides the field: the other robots (both teams) and the ball.
struct WorldView {
    std::vector<Eigen::Vector2d> robots_m;
    // Field-frame velocities in the order of robots_m; missing entries: standing.
    std::vector<Eigen::Vector2d> robots_vel_m_s;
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
    Eigen::Vector2d goal_m = Eigen::Vector2d::Zero(); // planned to: the goal or the nearest free point
    bool goal_moved = false;     // the goal was blocked: goal_m is the nearest free point
    bool avoided_motion = false; // re-planned around a robot the path would have met
    bool kept_previous = false;  // the previous frame's path was kept (stable plans)
    bool errt_reused = false;    // planner Errt or ErrtPartial: the kept ERRT path, no tree grown
};

// Frames per outcome, since construction.
struct PlannerCounts {
    std::uint64_t frames = 0;
    std::uint64_t subgoal = 0;
    std::uint64_t errt = 0;
    std::uint64_t errt_partial = 0;
    std::uint64_t none = 0;
    std::uint64_t goal_moved = 0;
    std::uint64_t avoided_motion = 0;
    std::uint64_t kept_previous = 0;
    std::uint64_t errt_reused = 0; // of errt and errt_partial: the kept path, no tree grown
    PlannerCounts &operator+=(const PlannerCounts &o);
};

class ControlModule {
public:
    explicit ControlModule(const ControlConfig &config = {});

    // One frame for one robot. `robot` is the (predicted) field-frame state.
    RobotCommand step(const State2D &robot, const NavigationGoal &goal, const WorldView &world);

    // The obstacle map step() plans in (for tests and tools).
    ObstacleMap obstacle_map(const NavigationGoal &goal, const WorldView &world) const;
    const ControlConfig &config() const { return config_; }
    const PlannerCounts &counts() const { return counts_; }

private:
    PlanResult plan(const ObstacleMap &map, const Eigen::Vector2d &start, const Eigen::Vector2d &goal,
                    PlannerUsed &used, bool &reused);
    // The kept ERRT path from `start` to `goal` when it may be followed in `map` this frame.
    std::optional<PlanResult> reuse_errt(const ObstacleMap &map, const Eigen::Vector2d &start,
                                         const Eigen::Vector2d &goal) const;
    // The first time the path meets a moving robot (index into world.robots_m) within
    // the horizon, when it does.
    std::optional<std::pair<std::size_t, double>> first_conflict(const State2D &robot,
                                                                 const std::vector<Eigen::Vector2d> &path,
                                                                 const WorldView &world) const;

    // Fills `map` (cleared first) with the obstacles of this goal and world.
    void fill_obstacle_map(const NavigationGoal &goal, const WorldView &world, ObstacleMap &map) const;

    ControlConfig config_;
    // The maps of step(), rebuilt in place every frame so that their storage is reused:
    // this frame's, the one with a robot's swept path, and one shrunk around the start.
    ObstacleMap map_;
    ObstacleMap swept_;
    ObstacleMap shrunk_;
    std::vector<Eigen::Vector2d> old_path_;   // the previous path from here (stable plans)
    mutable std::vector<std::size_t> moving_; // first_conflict: the robots that move
    mutable std::vector<double> segment_m_;   // first_conflict: the path's segment lengths
    ErrtPlanner errt_;
    SubGoalPlanner subgoal_;
    std::vector<Eigen::Vector2d> previous_path_;
    PlannerCounts counts_;
    // The last frame ended with ERRT short of its goal, unreachable_goal_.
    bool last_partial_ = false;
    Eigen::Vector2d unreachable_goal_ = Eigen::Vector2d::Zero();
    // The ERRT path to the goal being followed (empty: none): what ERRT or its reuse gave
    // last frame.
    struct KeptErrt {
        std::vector<Eigen::Vector2d> path; // start first, the goal last
        Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
        int age_frames = 0; // frames since ERRT planned it
    };
    KeptErrt kept_errt_;
    // The goal ERRT last found unreachable (in this frame's map or the one with a robot's
    // swept path) and its answer, the path to the tree node nearest to it.
    struct Unreachable {
        std::vector<Eigen::Vector2d> path; // empty: none
        Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
        std::uint64_t frame = 0; // counts_.frames when ERRT planned it
        int plans = 0;           // ERRT plans of it since (and with) the last full tree
    };
    Unreachable unreachable_;
    bool unreachable_known(const Eigen::Vector2d &goal) const;
};

} // namespace skuba::ai
