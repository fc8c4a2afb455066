#include "host_ai/strategy/simple_policy.hpp"

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"

namespace skuba::ai {

namespace {

constexpr double kKeep_m = 0.6;        // from the ball when the rules want 0.5 m
constexpr double kStopSpeed_m_s = 1.2; // the rules: 1.5 m/s
constexpr double kKickSpeed_m_s = 5.0;

Eigen::Vector2d unit_or(const Eigen::Vector2d &v, const Eigen::Vector2d &f)
{
    return v.norm() > 1e-9 ? Eigen::Vector2d(v.normalized()) : f;
}

double heading(const Eigen::Vector2d &v) { return std::atan2(v.y(), v.x()); }

} // namespace

std::vector<RobotTask> SimplePolicy::step(const StrategyInput &in) const
{
    const FieldGeometry &f = field_;
    const GameState &g = in.game;
    const Eigen::Vector2d &b = in.ball_m;
    const Eigen::Vector2d goal(f.half_length_m(), 0.0);
    const Eigen::Vector2d u = unit_or(goal - b, Eigen::Vector2d(1.0, 0.0));
    const double reach = f.robot_radius_m + f.ball_radius_m;
    // The robot nearest to the ball takes our restarts.
    int nearest = -1;
    double best = 1e9;
    for (const RobotView &r : in.own) {
        if (r.id != g.goalie_id && (r.pos_m - b).norm() < best) {
            best = (r.pos_m - b).norm();
            nearest = r.id;
        }
    }
    std::vector<RobotTask> tasks;
    double line_y = -2.0;
    for (const RobotView &me : in.own) {
        RobotTask t;
        t.id = me.id;
        t.max_speed_m_s = 2.5;
        t.ball_clearance_m = reach + 0.05;
        if (g.play == Play::Halt || g.play == Play::Timeout) {
            t.stop = true;
            t.note = "simple: halt";
            tasks.push_back(t);
            continue;
        }
        if (me.id == g.goalie_id) {
            t.role = Role::Goalie;
            t.avoid_defense_areas = false;
            t.target_m = Eigen::Vector2d(-f.half_length_m() + 0.05, std::clamp(b.y(), -0.4, 0.4));
            t.target_theta_rad = heading(b - t.target_m);
            t.note = "simple: goalie";
            tasks.push_back(t);
            continue;
        }
        t.role = Role::Attacker;
        const bool our_restart =
            g.ours && (g.play == Play::Kickoff || g.play == Play::FreeKick || g.play == Play::Penalty);
        const bool wait = g.play == Play::Stop || g.play == Play::BallPlacement ||
                          g.play == Play::KickoffPrepare || g.play == Play::PenaltyPrepare ||
                          ((g.play == Play::Kickoff || g.play == Play::FreeKick || g.play == Play::Penalty) &&
                           !our_restart);
        const bool kicker = our_restart ? me.id == nearest : !wait;
        if (g.play == Play::KickoffPrepare || g.play == Play::Kickoff || g.play == Play::PenaltyPrepare ||
            (g.play == Play::Penalty && !kicker)) {
            // Kick-off: own half, outside the centre circle; penalty: behind the mark.
            const bool penalty = g.play == Play::PenaltyPrepare || g.play == Play::Penalty;
            const double x = penalty ? (g.ours ? f.penalty_mark(Side::Right).x() - 1.0
                                               : f.penalty_mark(Side::Left).x() + 1.0)
                                     : -1.0;
            t.target_m = Eigen::Vector2d(x, line_y);
            line_y += 0.8;
            if ((g.play == Play::KickoffPrepare || g.play == Play::PenaltyPrepare) && g.ours &&
                me.id == nearest) {
                t.target_m = b - u * (reach + 0.15);
            }
            if (!(g.play == Play::Kickoff && g.ours && me.id == nearest)) {
                t.target_theta_rad = 0.0;
                t.ball_clearance_m = kKeep_m;
                t.note = "simple: position";
                tasks.push_back(t);
                continue;
            }
        } else if (wait || !kicker) {
            // Keep the distance: on the ray from the ball to our goal.
            const Eigen::Vector2d away = unit_or(me.pos_m - b, Eigen::Vector2d(-1.0, 0.0));
            t.target_m = (me.pos_m - b).norm() < kKeep_m ? Eigen::Vector2d(b + away * kKeep_m) : me.pos_m;
            t.target_theta_rad = heading(b - t.target_m);
            t.ball_clearance_m = kKeep_m;
            t.max_speed_m_s = kStopSpeed_m_s;
            t.note = "simple: keep away";
            tasks.push_back(t);
            continue;
        }
        // Go for the ball and kick it towards the goal.
        const Eigen::Vector2d rel = me.pos_m - b;
        const bool lined_up = rel.dot(-u) > 0.0 && std::abs(rel.dot(Eigen::Vector2d(-u.y(), u.x()))) < 0.05;
        t.target_theta_rad = heading(u);
        if (lined_up) {
            t.target_m = b - u * (reach - 0.02);
            t.avoid_ball = false;
            t.kick = KickKind::Flat;
            t.kick_speed_m_s = kKickSpeed_m_s;
            t.dribbler = 0.3;
            t.note = "simple: kick";
        } else {
            t.target_m = b - u * (reach + 0.08);
            t.note = "simple: go behind the ball";
        }
        tasks.push_back(t);
    }
    return tasks;
}

} // namespace skuba::ai
