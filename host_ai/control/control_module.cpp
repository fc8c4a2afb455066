#include "host_ai/control/control_module.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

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
    case PlannerUsed::ErrtPartial:
        return "errt_partial";
    }
    return "?";
}

PlannerCounts &PlannerCounts::operator+=(const PlannerCounts &o)
{
    frames += o.frames;
    subgoal += o.subgoal;
    errt += o.errt;
    errt_partial += o.errt_partial;
    none += o.none;
    goal_moved += o.goal_moved;
    avoided_motion += o.avoided_motion;
    kept_previous += o.kept_previous;
    errt_reused += o.errt_reused;
    return *this;
}

namespace {

ErrtConfig errt_config(const ControlConfig &c)
{
    ErrtConfig e = c.errt;
    e.partial_on_failure = true; // never give up: follow the tree towards the goal
    return e;
}

} // namespace

ControlModule::ControlModule(const ControlConfig &config)
    : config_(config),
      map_(config.field, config.margins.planner_clearance_m(config.field), config.margins.wall_gap_m),
      swept_(map_), shrunk_(map_), errt_(errt_config(config)), subgoal_(config.subgoal)
{
}

ObstacleMap ControlModule::obstacle_map(const NavigationGoal &goal, const WorldView &world) const
{
    ObstacleMap map(config_.field, config_.margins.planner_clearance_m(config_.field),
                    config_.margins.wall_gap_m);
    fill_obstacle_map(goal, world, map);
    return map;
}

void ControlModule::fill_obstacle_map(const NavigationGoal &goal, const WorldView &world,
                                      ObstacleMap &map) const
{
    map.clear();
    map.reserve(world.robots_m.size() + 2 + goal.keep_out.size(), 2);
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
    for (const Capsule &c : goal.keep_out)
        map.add_capsule(c);
    map.add_defense_areas(goal.avoid_own_defense_area, goal.avoid_opponent_defense_area,
                          goal.opponent_defense_extra_m);
}

namespace {

// `w` (an earlier path) followed again from `start`: its waypoints already passed dropped
// (those within 5 cm, and those the robot is beyond: across the line through the waypoint
// square to the segment that led to it), ending at `end`; nothing unless the start and
// every segment are free in `map`.
std::optional<PlanResult> follow_again(const ObstacleMap &map, const Vector2d &start,
                                       const std::vector<Vector2d> &w, const Vector2d &end, PlanStatus status)
{
    if (w.size() < 2 || !map.point_free(start))
        return std::nullopt; // the planners tolerate a start in collision, a kept path does not
    std::size_t k = 1;
    while (k + 1 < w.size() && ((w[k] - start).norm() < 0.05 || (start - w[k]).dot(w[k] - w[k - 1]) > 0.0))
        ++k;
    PlanResult r;
    r.status = status;
    r.waypoints_m.reserve(w.size() - k + 2);
    r.waypoints_m.push_back(start);
    r.waypoints_m.insert(r.waypoints_m.end(), w.begin() + static_cast<std::ptrdiff_t>(k), w.end() - 1);
    r.waypoints_m.push_back(end);
    const std::vector<Vector2d> &q = r.waypoints_m;
    for (std::size_t i = 1; i < q.size(); ++i) {
        if (!map.segment_free(q[i - 1], q[i]))
            return std::nullopt;
    }
    return r;
}

} // namespace

bool ControlModule::unreachable_known(const Vector2d &goal) const
{
    return !unreachable_.path.empty() &&
           counts_.frames - unreachable_.frame <=
               static_cast<std::uint64_t>(std::max(config_.errt_unreachable_memory_frames, 0)) &&
           (goal - unreachable_.goal_m).norm() <= config_.keep_goal_shift_m;
}

std::optional<PlanResult> ControlModule::reuse_errt(const ObstacleMap &map, const Vector2d &start,
                                                    const Vector2d &goal) const
{
    // The path to the goal followed last frame.
    const KeptErrt &kept = kept_errt_;
    if (kept.age_frames + 1 <= config_.errt_reuse_frames &&
        (goal - kept.goal_m).norm() <= config_.errt_reuse_goal_shift_m) {
        if (auto r = follow_again(map, start, kept.path, goal, PlanStatus::Found))
            return r;
    }
    // The answer for a goal known to be unreachable.
    const Unreachable &u = unreachable_;
    if (!u.path.empty() &&
        counts_.frames - u.frame <=
            static_cast<std::uint64_t>(std::max(config_.errt_reuse_unreachable_frames, 0)) &&
        (goal - u.goal_m).norm() <= config_.errt_reuse_goal_shift_m)
        return follow_again(map, start, u.path, u.path.back(), PlanStatus::Partial);
    return std::nullopt;
}

PlanResult ControlModule::plan(const ObstacleMap &map, const Vector2d &p, const Vector2d &goal,
                               PlannerUsed &used, bool &reused)
{
    PlanResult path;
    used = PlannerUsed::None;
    reused = false;
    if (config_.planner != PlannerChoice::Errt) {
        path = subgoal_.plan(map, p, goal);
        if (path.found()) {
            used = PlannerUsed::SubGoal;
            return path;
        }
    }
    if (config_.planner != PlannerChoice::SubGoal) {
        // ERRT whenever Sub-Goal fails: the kept path while it may be followed, else a new
        // plan (a small tree for a goal that stays unreachable, the full one now and then in
        // case the way opened).
        if (std::optional<PlanResult> kept = reuse_errt(map, p, goal)) {
            path = std::move(*kept);
            reused = true;
        } else {
            const bool known = unreachable_known(goal);
            const bool small = known && unreachable_.plans % std::max(config_.errt_full_every, 1) != 0;
            path = errt_.plan(map, p, goal, small ? config_.errt_retry_nodes : 0);
            bool full = !small;
            if (small && !path.found() && path.status != PlanStatus::Partial) {
                // The small tree gave nothing to follow (no node nearer to the goal than the
                // start): the full one at once, so that the robot does not stand still.
                path = errt_.plan(map, p, goal, 0);
                full = true;
            }
            if (path.status == PlanStatus::Partial && path.waypoints_m.size() >= 2) {
                unreachable_.plans = full ? 1 : unreachable_.plans + 1;
                unreachable_.path = path.waypoints_m;
                unreachable_.goal_m = goal;
                unreachable_.frame = counts_.frames;
            } else if (known) {
                unreachable_.path.clear(); // the way opened, or nothing to follow
            }
        }
        if (path.found())
            used = PlannerUsed::Errt;
        else if (path.status == PlanStatus::Partial)
            used = PlannerUsed::ErrtPartial;
    }
    return path;
}

std::optional<std::pair<std::size_t, double>> ControlModule::first_conflict(const State2D &robot,
                                                                            const std::vector<Vector2d> &path,
                                                                            const WorldView &world) const
{
    if (path.size() < 2 || world.robots_vel_m_s.empty())
        return std::nullopt;
    const RobotLimits &L = config_.limits;
    // Progress along the path: from the current speed towards a cruise speed between the
    // forward and the sideways limits at the smaller acceleration.
    const double v_max = 0.5 * (L.max_vel_forward_m_s + L.max_vel_sideways_m_s);
    const double a = std::min(L.max_acc_forward_m_s2, L.max_acc_sideways_m_s2);
    const double v0 = std::min(robot.vel_m_s.norm(), v_max);
    const double total = path_length_m(path);
    const double contact = 2.0 * config_.field.robot_radius_m + config_.margins.obstacle_gap_m;
    // The robots that count as moving and the path's segment lengths do not change with t.
    std::vector<std::size_t> &moving = moving_;
    moving.clear();
    for (std::size_t j = 0; j < world.robots_m.size() && j < world.robots_vel_m_s.size(); ++j) {
        if (!(world.robots_vel_m_s[j].norm() < config_.prediction_min_speed_m_s))
            moving.push_back(j);
    }
    if (moving.empty())
        return std::nullopt;
    std::vector<double> &seg = segment_m_;
    seg.assign(path.size(), 0.0);
    for (std::size_t k = 1; k < path.size(); ++k)
        seg[k] = (path[k] - path[k - 1]).norm();
    for (double t = config_.prediction_step_s; t <= config_.prediction_horizon_s + 1e-9;
         t += config_.prediction_step_s) {
        const double t_acc = (v_max - v0) / a;
        const double s =
            t < t_acc ? v0 * t + 0.5 * a * t * t : v0 * t_acc + 0.5 * a * t_acc * t_acc + v_max * (t - t_acc);
        if (s >= total + contact)
            break;
        // The point at arc length s.
        Vector2d q = path.back();
        double left = s;
        for (std::size_t k = 1; k < path.size(); ++k) {
            const double l = seg[k];
            if (left <= l) {
                q = l > 1e-12 ? Vector2d(path[k - 1] + (path[k] - path[k - 1]) * (left / l)) : path[k - 1];
                break;
            }
            left -= l;
        }
        for (const std::size_t j : moving) {
            if ((world.robots_m[j] + world.robots_vel_m_s[j] * t - q).norm() < contact)
                return std::make_pair(j, t);
        }
    }
    return std::nullopt;
}

RobotCommand ControlModule::step(const State2D &robot, const NavigationGoal &goal, const WorldView &world)
{
    RobotCommand cmd;
    ObstacleMap &map = map_;
    fill_obstacle_map(goal, world, map);
    const Vector2d p = robot.pos_m;
    ++counts_.frames;

    // A blocked goal becomes the nearest free point.
    auto free_goal = [&](const ObstacleMap &m) {
        if (m.point_free(goal.pos_m))
            return goal.pos_m;
        cmd.goal_moved = true;
        const std::optional<Vector2d> q = m.nearest_free_point(goal.pos_m, 3.0, p);
        if (!q)
            return p;
        // A little further out than the surface: a robot that overshoots its stop by a few
        // centimetres then does not touch what it stops at (another robot, a wall).
        const Vector2d out = *q - goal.pos_m;
        const Vector2d further =
            out.norm() > 1e-9 ? Vector2d(*q + out.normalized() * config_.moved_goal_gap_m) : *q;
        return m.point_free(further) ? further : *q;
    };
    Vector2d goal_m = free_goal(map);
    const bool previous_partial = last_partial_;
    // A start inside an obstacle's clearance (tracking error, a robot that came close,
    // STOP near the ball): first straight out to the nearest free point, then on. Planning
    // from the start with the obstacle shrunk would let the robot creep in frame by frame.
    // A shallow intrusion (up to shallow_intrusion_m) is left along the way instead.
    auto plan_from_free_start = [&](const ObstacleMap &m_full, const Vector2d &g, PlannerUsed &used,
                                    bool &reused) {
        const ObstacleMap *shrunk = &m_full;
        if (!m_full.point_free(p)) {
            shrunk_ = m_full;
            shrunk_.shrink_around(p, config_.shallow_intrusion_m);
            shrunk = &shrunk_;
        }
        const ObstacleMap &m = *shrunk;
        if (shrunk != &m_full && !m.point_free(p)) { // m_full holds p free
            const auto out = m.nearest_free_point(p, config_.escape_max_m);
            if (out && (*out - p).norm() > 1e-6) {
                PlanResult r = plan(m, *out, g, used, reused);
                if (!r.waypoints_m.empty()) {
                    r.waypoints_m.insert(r.waypoints_m.begin(), p);
                    return r;
                }
            }
        }
        return plan(m, p, g, used, reused);
    };
    cmd.path = plan_from_free_start(map, goal_m, cmd.planner, cmd.errt_reused);

    // Predicted motion of the others: re-plan around the space a robot sweeps until the
    // time the path would meet it.
    if (const auto conflict = first_conflict(robot, cmd.path.waypoints_m, world)) {
        const auto [j, t] = *conflict;
        ObstacleMap &swept = swept_;
        swept = map;
        const Vector2d &o = world.robots_m[j];
        // Swept from now until a while after the meeting (it keeps going).
        const double t_end = std::min(t + config_.prediction_after_s,
                                      config_.prediction_horizon_s + config_.prediction_after_s);
        swept.add_capsule(Capsule{o, o + world.robots_vel_m_s[j] * t_end, config_.field.robot_radius_m});
        PlannerUsed used = PlannerUsed::None;
        bool reused = false;
        const Vector2d g2 =
            swept.point_free(goal_m) ? goal_m : swept.nearest_free_point(goal_m, 3.0, p).value_or(goal_m);
        PlanResult alt = plan_from_free_start(swept, g2, used, reused);
        if (alt.found() || (alt.status == PlanStatus::Partial && !cmd.path.found())) {
            cmd.path = std::move(alt);
            cmd.planner = used;
            cmd.errt_reused = reused;
            cmd.avoided_motion = true;
            goal_m = g2;
            std::swap(map_, swept_); // `map` now holds the swept path
        }
    }

    // Stable plans: keep the previous path while it stays free and not much longer.
    if (cmd.path.found() && previous_path_.size() >= 2 &&
        (previous_path_.back() - goal_m).norm() <= config_.keep_goal_shift_m) {
        std::vector<Vector2d> &old = old_path_;
        old.assign(1, p);
        // Drop the waypoints already passed (the next one is the first still ahead).
        std::size_t k = 1;
        while (k + 1 < previous_path_.size() && (previous_path_[k] - p).norm() < 0.05)
            ++k;
        old.insert(old.end(), previous_path_.begin() + static_cast<std::ptrdiff_t>(k),
                   previous_path_.end() - 1);
        old.push_back(goal_m);
        // Only against a flip: the new path passes on the other side of the straight line
        // (tested first: the map queries below only matter then).
        auto side = [&](const std::vector<Vector2d> &w) {
            const Vector2d d = goal_m - p;
            return w.size() > 2 ? (d.x() * (w[1] - p).y() - d.y() * (w[1] - p).x() >= 0.0 ? 1 : -1) : 0;
        };
        const int s_old = side(old), s_new = side(cmd.path.waypoints_m);
        bool free = s_old != 0 && s_new != 0 && s_old != s_new;
        // Only from a free start (else the new path leaves the obstacle first), every
        // segment free.
        free = free && map.point_free(p);
        for (std::size_t i = 1; i < old.size() && free; ++i)
            free = map.segment_free(old[i - 1], old[i]);
        // ...and the way to its next waypoint not grazing an obstacle (tracking error).
        for (int k2 = 0; k2 <= 10 && free && old.size() >= 2; ++k2)
            free = map.clear_by(old[0] + (old[1] - old[0]) * (k2 / 10.0), config_.keep_path_gap_m);
        if (free) {
            // Not shortcut: a shortcut from here would graze the obstacle it went round.
            if (path_length_m(old) <=
                    config_.keep_path_ratio * cmd.path.length_m() + config_.keep_path_extra_m &&
                old.size() >= 2) {
                cmd.path.waypoints_m.swap(old);
                cmd.kept_previous = true;
            }
        }
    }
    // Still unreachable: the previous partial path while it is free and gets nearer.
    if (cmd.planner == PlannerUsed::ErrtPartial && previous_partial && previous_path_.size() >= 2 &&
        cmd.path.waypoints_m.size() >= 2 &&
        (unreachable_goal_ - goal_m).norm() <= config_.keep_goal_shift_m) {
        std::vector<Vector2d> &old = old_path_;
        old.assign(1, p);
        std::size_t k = 1;
        while (k + 1 < previous_path_.size() && (previous_path_[k] - p).norm() < 0.05)
            ++k;
        old.insert(old.end(), previous_path_.begin() + static_cast<std::ptrdiff_t>(k), previous_path_.end());
        bool free = map.point_free(p);
        for (std::size_t i = 1; i < old.size() && free; ++i)
            free = map.segment_free(old[i - 1], old[i]);
        if (free && (old.back() - goal_m).norm() + 0.01 < (cmd.path.waypoints_m.back() - goal_m).norm()) {
            cmd.path.waypoints_m.swap(old);
            cmd.kept_previous = true;
        }
    }
    last_partial_ = cmd.planner == PlannerUsed::ErrtPartial;
    if (last_partial_) {
        unreachable_goal_ = goal_m;
    }
    previous_path_ = cmd.path.waypoints_m;
    cmd.goal_m = goal_m;
    // The ERRT path to follow next frame: this frame's, when ERRT (or its reuse) gave one to
    // the goal (an unreachable goal's answer is kept by plan()).
    if (cmd.planner == PlannerUsed::Errt && cmd.path.waypoints_m.size() >= 2) {
        kept_errt_.age_frames = cmd.errt_reused ? kept_errt_.age_frames + 1 : 0;
        kept_errt_.path = cmd.path.waypoints_m;
        kept_errt_.goal_m = goal_m;
    } else {
        kept_errt_.path.clear();
        kept_errt_.age_frames = 0;
    }
    if (cmd.planner != PlannerUsed::Errt && cmd.planner != PlannerUsed::ErrtPartial)
        cmd.errt_reused = false;

    switch (cmd.planner) {
    case PlannerUsed::SubGoal:
        ++counts_.subgoal;
        break;
    case PlannerUsed::Errt:
        ++counts_.errt;
        break;
    case PlannerUsed::ErrtPartial:
        ++counts_.errt_partial;
        break;
    case PlannerUsed::None:
        ++counts_.none;
        break;
    }
    counts_.goal_moved += cmd.goal_moved ? 1 : 0;
    counts_.avoided_motion += cmd.avoided_motion ? 1 : 0;
    counts_.kept_previous += cmd.kept_previous ? 1 : 0;
    counts_.errt_reused += cmd.errt_reused ? 1 : 0;

    const RobotLimits &L = config_.limits;
    Vector2d waypoint = p; // no path: brake to a stop where we are
    Vector2d waypoint_vel = Vector2d::Zero();
    if (cmd.path.waypoints_m.size() >= 2) {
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
    cmd.reached = (goal_m - p).norm() <= config_.reached_tolerance_m;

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
