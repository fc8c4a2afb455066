#include "host_ai/strategy/strategy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include "common/constants.hpp"

namespace skuba::ai {

namespace {


double heading_of(const Eigen::Vector2d &v) { return std::atan2(v.y(), v.x()); }

Eigen::Vector2d unit_or(const Eigen::Vector2d &v, const Eigen::Vector2d &fallback)
{
    const double n = v.norm();
    return n > 1e-9 ? Eigen::Vector2d(v / n) : fallback;
}

// Moves p out of the disc (c, r): onto its rim, along c->p (or towards -x if p == c).
Eigen::Vector2d push_out(const Eigen::Vector2d &p, const Eigen::Vector2d &c, double r)
{
    const Eigen::Vector2d d = p - c;
    if (d.norm() >= r) {
        return p;
    }
    return c + unit_or(d, Eigen::Vector2d(-1.0, 0.0)) * r;
}

double segment_distance(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Eigen::Vector2d &p)
{
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (a + t * ab - p).norm();
}

} // namespace

const char *role_name(Role r)
{
    switch (r) {
    case Role::Goalie:
        return "goalie";
    case Role::Attacker:
        return "attacker";
    case Role::SupportAttacker:
        return "support";
    case Role::Defender:
        return "defender";
    case Role::Idle:
        return "idle";
    }
    return "?";
}

std::optional<ShotTarget> best_shot(const FieldGeometry &field, const Eigen::Vector2d &from,
                                   const std::vector<RobotView> &opponents)
{
    const double gx = field.length_m / 2.0;
    if (from.x() >= gx) {
        return std::nullopt;
    }
    // Open angular intervals of the goal mouth, narrowed by the ball's radius at the posts.
    const double post = field.goal_width_m / 2.0 - field.ball_radius_m;
    std::vector<std::pair<double, double>> open = {
        {std::atan2(-post - from.y(), gx - from.x()), std::atan2(post - from.y(), gx - from.x())}};
    const double block_r = field.robot_radius_m + field.ball_radius_m;
    for (const auto &o : opponents) {
        const Eigen::Vector2d d = o.pos_m - from;
        if (d.x() <= -block_r || d.norm() < 1e-6) {
            continue; // behind the shooter
        }
        const double c = heading_of(d);
        const double half = std::asin(std::min(1.0, block_r / d.norm()));
        std::vector<std::pair<double, double>> next;
        for (const auto &[lo, hi] : open) {
            if (c + half <= lo || c - half >= hi) {
                next.emplace_back(lo, hi);
                continue;
            }
            if (c - half > lo) {
                next.emplace_back(lo, c - half);
            }
            if (c + half < hi) {
                next.emplace_back(c + half, hi);
            }
        }
        open = std::move(next);
    }
    const auto widest = std::max_element(open.begin(), open.end(), [](const auto &a, const auto &b) {
        return a.second - a.first < b.second - b.first;
    });
    if (widest == open.end() || widest->second <= widest->first) {
        return std::nullopt;
    }
    const double mid = 0.5 * (widest->first + widest->second);
    const double y = from.y() + std::tan(mid) * (gx - from.x());
    return ShotTarget{Eigen::Vector2d(gx, y), widest->second - widest->first};
}

bool lane_clear(const FieldGeometry &field, const Eigen::Vector2d &a, const Eigen::Vector2d &b,
               const std::vector<RobotView> &opponents)
{
    const double r = field.robot_radius_m + field.ball_radius_m;
    return std::none_of(opponents.begin(), opponents.end(),
                        [&](const RobotView &o) { return segment_distance(a, b, o.pos_m) < r; });
}

std::vector<RobotTask> StrategyModule::step(const StrategyInput &in)
{
    std::vector<RobotTask> tasks(in.own.size());
    for (size_t i = 0; i < in.own.size(); ++i) {
        tasks[i].id = in.own[i].id;
        tasks[i].target_m = in.own[i].pos_m;
        tasks[i].target_theta_rad = in.own[i].theta_rad;
        tasks[i].max_speed_m_s = cfg_.robot_max_speed_m_s;
    }
    if (tasks.empty()) {
        return tasks;
    }
    assign_roles(in, tasks);
    const FieldGeometry &f = cfg_.field;
    const GameState &g = in.game;

    switch (g.play) {
    case Play::Halt:
    case Play::Timeout:
        for (auto &t : tasks) {
            t.stop = true;
            t.note = g.play == Play::Halt ? "halt" : "timeout";
        }
        return tasks;
    case Play::KickoffPrepare:
        formation(in, tasks, g.ours);
        break;
    case Play::Kickoff:
        formation(in, tasks, g.ours);
        if (g.ours) {
            for (size_t i = 0; i < tasks.size(); ++i) {
                if (tasks[i].role == Role::Attacker) {
                    attacker_task(in, in.own[i], tasks, tasks[i], true);
                }
            }
        }
        break;
    case Play::PenaltyPrepare:
    case Play::Penalty:
        penalty_positions(in, tasks);
        break;
    case Play::FreeKick:
        normal_play(in, tasks);
        if (!g.ours) {
            for (auto &t : tasks) {
                if (t.role == Role::Attacker) {
                    // Stand between the ball and our goal, at the legal distance.
                    const Eigen::Vector2d u = unit_or(f.goal_centre(Side::Left) - in.ball_m, Eigen::Vector2d(-1.0, 0.0));
                    t.target_m = in.ball_m + u * cfg_.stop_clearance_m;
                    t.target_theta_rad = heading_of(-u);
                    t.kick = KickKind::None;
                    t.dribbler = 0.0;
                    t.note = "block free kick";
                }
                t.ball_clearance_m = std::max(t.ball_clearance_m, cfg_.stop_clearance_m);
                t.avoid_ball = true;
            }
        }
        break;
    case Play::BallPlacement:
        normal_play(in, tasks);
        for (size_t i = 0; i < tasks.size(); ++i) {
            RobotTask &t = tasks[i];
            if (g.ours && t.role == Role::Attacker) {
                const RobotView &me = in.own[i];
                const Eigen::Vector2d to_target = g.placement_target_m - in.ball_m;
                const Eigen::Vector2d u =
                    unit_or(to_target, unit_or(in.ball_m - me.pos_m, Eigen::Vector2d(1.0, 0.0)));
                const double reach = f.robot_radius_m + f.ball_radius_m;
                t.kick = KickKind::None;
                t.target_theta_rad = heading_of(u);
                if (to_target.norm() < 0.08 && !me.has_ball) {
                    t.target_m = in.ball_m - u * (reach + 0.3); // placed: back off
                    t.dribbler = 0.0;
                    t.note = "placement done";
                } else if (me.has_ball) {
                    t.target_m = g.placement_target_m - u * reach;
                    t.dribbler = to_target.norm() < 0.08 ? 0.0 : 1.0;
                    t.avoid_ball = false;
                    t.max_speed_m_s = 1.0;
                    t.note = "carry ball to placement";
                } else {
                    t.target_m = in.ball_m - u * (reach - 0.01);
                    t.dribbler = 1.0;
                    t.avoid_ball = false;
                    t.max_speed_m_s = 1.5;
                    t.note = "fetch ball for placement";
                }
            } else {
                t.kick = KickKind::None;
                t.dribbler = 0.0;
                t.target_m = push_out(t.target_m, in.ball_m, cfg_.stop_clearance_m);
                t.target_m = push_out(t.target_m, g.placement_target_m, cfg_.stop_clearance_m);
                t.ball_clearance_m = cfg_.stop_clearance_m;
                t.avoid_ball = true;
            }
        }
        break;
    case Play::Stop:
        normal_play(in, tasks);
        for (auto &t : tasks) {
            if (t.role == Role::Attacker) {
                const Eigen::Vector2d u = unit_or(f.goal_centre(Side::Right) - in.ball_m, Eigen::Vector2d(1.0, 0.0));
                t.target_m = in.ball_m - u * cfg_.stop_clearance_m;
                t.target_theta_rad = heading_of(u);
                t.note = "wait behind ball (stop)";
            }
            t.target_m = push_out(t.target_m, in.ball_m, cfg_.stop_clearance_m);
            t.ball_clearance_m = cfg_.stop_clearance_m;
            t.avoid_ball = true;
            t.kick = KickKind::None;
            t.dribbler = 0.0;
            t.max_speed_m_s = std::min(t.max_speed_m_s, cfg_.stop_max_speed_m_s);
        }
        break;
    case Play::Running:
        normal_play(in, tasks);
        break;
    }

    // Every target inside the field; only the goalie inside our defence area; nobody in theirs.
    for (auto &t : tasks) {
        const double m = f.robot_radius_m;
        t.target_m.x() = std::clamp(t.target_m.x(), -f.length_m / 2.0 + m, f.length_m / 2.0 - m);
        t.target_m.y() = std::clamp(t.target_m.y(), -f.width_m / 2.0 + m, f.width_m / 2.0 - m);
        for (const bool own : {true, false}) {
            if ((own && t.role == Role::Goalie) || !f.in_defense_area(t.target_m, own ? Side::Left : Side::Right, m)) {
                continue;
            }
            const double gx = own ? -f.length_m / 2.0 : f.length_m / 2.0;
            const double front = gx + (own ? 1.0 : -1.0) * (f.defense_depth_m + m + 0.02);
            const double side = f.defense_width_m / 2.0 + m + 0.02;
            // Leave by the nearer edge: the front line, or a side.
            if (std::abs(t.target_m.x() - front) < side - std::abs(t.target_m.y())) {
                t.target_m.x() = front;
            } else {
                t.target_m.y() = t.target_m.y() >= 0.0 ? side : -side;
            }
        }
    }
    return tasks;
}

void StrategyModule::assign_roles(const StrategyInput &in, std::vector<RobotTask> &tasks)
{
    std::vector<size_t> free;
    for (size_t i = 0; i < in.own.size(); ++i) {
        if (in.own[i].id == in.game.goalie_id) {
            tasks[i].role = Role::Goalie;
        } else {
            free.push_back(i);
        }
    }
    if (free.empty()) {
        attacker_id_ = -1;
        return;
    }
    // Attacker: the robot nearest to the ball, with hysteresis so that roles do not flap.
    auto dist = [&](size_t i) { return (in.own[i].pos_m - in.ball_m).norm(); };
    size_t best = free.front();
    for (size_t i : free) {
        if (dist(i) < dist(best)) {
            best = i;
        }
    }
    for (size_t i : free) {
        if (in.own[i].id == attacker_id_ && dist(best) > cfg_.attacker_hysteresis * dist(i)) {
            best = i;
        }
    }
    tasks[best].role = Role::Attacker;
    attacker_id_ = in.own[best].id;
    free.erase(std::find(free.begin(), free.end(), best));
    // The rest alternate defender / supporting attacker, defence first; which robot
    // takes which spot is settled by the position tasks (nearest robot per spot).
    for (size_t k = 0; k < free.size(); ++k) {
        tasks[free[k]].role = (k % 2 == 0) ? Role::Defender : Role::SupportAttacker;
    }
}

void StrategyModule::normal_play(const StrategyInput &in, std::vector<RobotTask> &tasks) const
{
    for (size_t i = 0; i < tasks.size(); ++i) {
        RobotTask &t = tasks[i];
        t.ball_clearance_m = cfg_.field.robot_radius_m + cfg_.field.ball_radius_m + 0.05;
        if (t.role == Role::Goalie) {
            goalie_task(in, t);
        }
    }
    defender_tasks(in, tasks);
    support_tasks(in, tasks);
    for (size_t i = 0; i < tasks.size(); ++i) {
        if (tasks[i].role == Role::Attacker) {
            const bool may_shoot = !(in.game.play == Play::FreeKick && in.game.indirect);
            attacker_task(in, in.own[i], tasks, tasks[i], may_shoot);
        }
    }
}

void StrategyModule::goalie_task(const StrategyInput &in, RobotTask &t) const
{
    const FieldGeometry &f = cfg_.field;
    const Eigen::Vector2d goal = f.goal_centre(Side::Left);
    const double line_x = goal.x() + f.robot_radius_m + 0.05;
    const double max_y = f.goal_width_m / 2.0 - f.robot_radius_m * 0.5;
    t.avoid_defense_areas = false;
    t.target_theta_rad = heading_of(in.ball_m - goal);
    const Eigen::Vector2d &b = in.ball_m;
    const Eigen::Vector2d &v = in.ball_vel_m_s;
    if (f.in_defense_area(b, Side::Left) && v.norm() < 0.5) {
        // A slow ball in our defence area: clear it with a chip towards the other half.
        const Eigen::Vector2d u = unit_or(b - goal, Eigen::Vector2d(1.0, 0.0));
        t.target_m = b - u * (f.robot_radius_m + f.ball_radius_m - 0.01);
        t.target_theta_rad = heading_of(u);
        t.avoid_ball = false;
        t.dribbler = 0.3;
        t.kick = KickKind::Chip;
        t.kick_speed_m_s = 4.0;
        t.note = "clear ball";
        return;
    }
    double y;
    if (v.x() < -0.5 && b.x() > line_x) {
        y = b.y() + v.y() * (line_x - b.x()) / v.x(); // where the ball crosses our line
        t.note = "intercept shot";
    } else {
        // On the line from the goal centre to the ball, at the goal line.
        const double dx = std::max(b.x() - goal.x(), 0.05);
        y = (b.y() - goal.y()) * (line_x - goal.x()) / dx;
        t.note = "cover goal";
    }
    t.target_m = Eigen::Vector2d(line_x, std::clamp(y, -max_y, max_y));
    t.max_speed_m_s = cfg_.robot_max_speed_m_s;
}

void StrategyModule::defender_tasks(const StrategyInput &in, std::vector<RobotTask> &tasks) const
{
    const FieldGeometry &f = cfg_.field;
    std::vector<size_t> who;
    for (size_t i = 0; i < tasks.size(); ++i) {
        if (tasks[i].role == Role::Defender) {
            who.push_back(i);
        }
    }
    if (who.empty()) {
        return;
    }
    // Spots on the ray from our goal to the ball, just outside the defence area, spread
    // sideways by a robot diameter and a bit.
    const Eigen::Vector2d goal = f.goal_centre(Side::Left);
    const Eigen::Vector2d u = unit_or(in.ball_m - goal, Eigen::Vector2d(1.0, 0.0));
    const double hx = f.defense_depth_m + f.robot_radius_m + 0.05;
    const double hy = f.defense_width_m / 2.0 + f.robot_radius_m + 0.05;
    // Distance along u to leave the box |dx| <= hx, |dy| <= hy.
    const double s =
        std::min(u.x() > 1e-9 ? hx / u.x() : 1e9, std::abs(u.y()) > 1e-9 ? hy / std::abs(u.y()) : 1e9);
    const Eigen::Vector2d centre = goal + u * s;
    const Eigen::Vector2d side(-u.y(), u.x());
    std::vector<Eigen::Vector2d> spots;
    const double spread = 2.0 * f.robot_radius_m + 0.04;
    for (size_t k = 0; k < who.size(); ++k) {
        spots.push_back(
            centre +
            side * ((static_cast<double>(k) - 0.5 * (static_cast<double>(who.size()) - 1.0)) * spread));
    }
    // Nearest robot to each spot, greedily over all pairs.
    std::vector<bool> used_robot(who.size(), false), used_spot(spots.size(), false);
    for (size_t n = 0; n < who.size(); ++n) {
        double best = std::numeric_limits<double>::infinity();
        size_t br = 0, bs = 0;
        for (size_t r = 0; r < who.size(); ++r) {
            for (size_t sp = 0; sp < spots.size(); ++sp) {
                const double d = (in.own[who[r]].pos_m - spots[sp]).norm();
                if (!used_robot[r] && !used_spot[sp] && d < best) {
                    best = d;
                    br = r;
                    bs = sp;
                }
            }
        }
        used_robot[br] = used_spot[bs] = true;
        RobotTask &t = tasks[who[br]];
        t.target_m = spots[bs];
        t.target_theta_rad = heading_of(in.ball_m - spots[bs]);
        t.note = "defend";
    }
}

void StrategyModule::support_tasks(const StrategyInput &in, std::vector<RobotTask> &tasks) const
{
    const FieldGeometry &f = cfg_.field;
    const double side = in.ball_m.y() >= 0.0 ? -1.0 : 1.0; // the half away from the ball
    const std::vector<Eigen::Vector2d> spots = {
        {std::clamp(in.ball_m.x() + 1.5, 0.5, f.length_m / 2.0 - f.defense_depth_m - 0.5),
         side * f.width_m / 4.0},
        {std::clamp(in.ball_m.x() - 0.5, -0.5, f.length_m / 4.0), -side * f.width_m / 3.0},
        {0.0, side * f.width_m / 3.0}};
    size_t k = 0;
    for (auto &t : tasks) {
        if (t.role != Role::SupportAttacker) {
            continue;
        }
        t.target_m = spots[std::min(k, spots.size() - 1)];
        if (k >= spots.size()) {
            t.target_m.x() -= 0.5 * static_cast<double>(k - spots.size() + 1);
        }
        t.target_theta_rad = heading_of(in.ball_m - t.target_m);
        t.note = "get open";
        ++k;
    }
}

void StrategyModule::attacker_task(const StrategyInput &in, const RobotView &me,
                                  const std::vector<RobotTask> &tasks, RobotTask &t, bool may_shoot) const
{
    const FieldGeometry &f = cfg_.field;
    const Eigen::Vector2d &b = in.ball_m;
    // Where to send the ball: an open shot, else a pass to a supporting attacker with a
    // clear lane (and a shot of his own), else a chip towards the goal.
    Eigen::Vector2d aim = f.goal_centre(Side::Right);
    KickKind kick = KickKind::Chip;
    double speed = 4.0;
    const auto shot = best_shot(f, b, in.opponents);
    if (may_shoot && shot && shot->open_angle_rad >= cfg_.shoot_min_open_rad) {
        aim = shot->point_m;
        kick = KickKind::Flat;
        speed = cfg_.shot_speed_m_s;
        t.note = "shoot";
    } else {
        double best_open = -1.0;
        for (size_t j = 0; j < tasks.size(); ++j) {
            if (tasks[j].role != Role::SupportAttacker) {
                continue;
            }
            const Eigen::Vector2d &mate = in.own[j].pos_m;
            if ((mate - b).norm() < 0.5 || !lane_clear(f, b, mate, in.opponents)) {
                continue;
            }
            const auto mate_shot = best_shot(f, mate, in.opponents);
            const double open = mate_shot ? mate_shot->open_angle_rad : 0.0;
            if (open > best_open) {
                best_open = open;
                aim = mate;
            }
        }
        if (best_open >= 0.0) {
            const double d = (aim - b).norm();
            kick = KickKind::Flat;
            speed = std::min(cfg_.max_kick_speed_m_s,
                             std::sqrt(cfg_.pass_arrival_speed_m_s * cfg_.pass_arrival_speed_m_s +
                                       2.0 * cfg_.ball_rolling_decel_m_s2 * d));
            t.note = "pass";
        } else {
            t.note = may_shoot ? "chip at goal" : "chip forward (indirect)";
        }
    }
    const Eigen::Vector2d u = unit_or(aim - b, Eigen::Vector2d(1.0, 0.0));
    const double reach = f.robot_radius_m + f.ball_radius_m;
    const Eigen::Vector2d behind = b - u * (reach + 0.06);
    const Eigen::Vector2d rel = me.pos_m - b;
    const double along = rel.dot(-u); // how far behind the ball
    const double lateral = std::abs(rel.dot(Eigen::Vector2d(-u.y(), u.x())));
    const double facing_err = std::abs(std::remainder(me.theta_rad - heading_of(u), 2.0 * kPi));
    t.target_theta_rad = heading_of(u);
    if (me.has_ball || (along > 0.0 && lateral < 0.04 && facing_err < 0.15)) {
        // Lined up: drive onto the ball; the kicker fires when the breakbeam sees it.
        t.target_m = b - u * (reach - 0.02);
        t.avoid_ball = false;
        t.dribbler = 0.5;
        t.kick = kick;
        t.kick_speed_m_s = speed;
        t.kick_on_breakbeam = true;
    } else {
        t.target_m = behind;
        t.avoid_ball = true;
        t.dribbler = 0.0;
        t.kick = KickKind::None;
        t.note += " (get behind ball)";
    }
}

void StrategyModule::formation(const StrategyInput &in, std::vector<RobotTask> &tasks, bool ours) const
{
    const FieldGeometry &f = cfg_.field;
    const double keep = f.center_circle_radius_m + f.robot_radius_m + 0.1;
    // Own half, outside the centre circle; the kicker (ours) close behind the ball.
    const std::vector<Eigen::Vector2d> spots = {{-keep, 0.0}, {-1.2, 1.2}, {-1.2, -1.2}, {-2.2, 0.6},
                                                {-2.2, -0.6}, {-1.0, 2.0}, {-1.0, -2.0}};
    size_t k = 1;
    for (size_t i = 0; i < tasks.size(); ++i) {
        RobotTask &t = tasks[i];
        t.kick = KickKind::None;
        t.dribbler = 0.0;
        t.avoid_ball = true;
        t.ball_clearance_m = keep;
        if (t.role == Role::Goalie) {
            goalie_task(in, t);
            continue;
        }
        if (t.role == Role::Attacker) {
            t.target_m = ours ? Eigen::Vector2d(-(f.robot_radius_m + f.ball_radius_m + 0.1), 0.0) : spots[0];
            t.ball_clearance_m = ours ? f.robot_radius_m + f.ball_radius_m + 0.05 : keep;
            t.note = ours ? "kick-off kicker" : "kick-off (theirs)";
        } else {
            t.target_m = spots[std::min(k, spots.size() - 1)];
            ++k;
            t.note = "kick-off position";
        }
        t.target_theta_rad = 0.0;
    }
}

void StrategyModule::penalty_positions(const StrategyInput &in, std::vector<RobotTask> &tasks) const
{
    const FieldGeometry &f = cfg_.field;
    const bool ours = in.game.ours;
    const double gx = ours ? f.length_m / 2.0 : -f.length_m / 2.0;
    const Eigen::Vector2d mark(gx + (ours ? -1.0 : 1.0) * f.penalty_mark_distance_m, 0.0);
    // Everyone but the kicker and the defending goalie stays 0.4 m behind the ball.
    const double behind_x = mark.x() + (ours ? -1.0 : 1.0) * (0.4 + f.robot_radius_m + 0.1);
    double y = -1.5;
    for (size_t i = 0; i < tasks.size(); ++i) {
        RobotTask &t = tasks[i];
        t.kick = KickKind::None;
        t.dribbler = 0.0;
        if (t.role == Role::Goalie) {
            if (ours) {
                t.target_m = Eigen::Vector2d(f.goal_centre(Side::Left).x() + f.robot_radius_m + 0.05, 0.0);
                t.avoid_defense_areas = false;
                t.note = "goalie (our penalty)";
            } else {
                goalie_task(in, t);
                t.target_m.x() = f.goal_centre(Side::Left).x() + f.robot_radius_m; // on the goal line
                t.note = "goalie on the line (penalty)";
            }
            continue;
        }
        if (ours && t.role == Role::Attacker) {
            if (in.game.play == Play::Penalty) {
                attacker_task(in, in.own[i], tasks, t, true);
            } else {
                t.target_m = in.ball_m - Eigen::Vector2d(f.robot_radius_m + f.ball_radius_m + 0.1, 0.0);
                t.target_theta_rad = 0.0;
                t.note = "penalty kicker";
            }
            continue;
        }
        t.target_m = Eigen::Vector2d(behind_x, y);
        t.target_theta_rad = ours ? 0.0 : kPi;
        t.note = "penalty: behind the ball";
        y += 0.6;
    }
}

} // namespace skuba::ai
