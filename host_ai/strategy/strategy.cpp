#include "host_ai/strategy/strategy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "common/constants.hpp"
#include "host_ai/strategy/skills.hpp"

namespace skuba::ai {

namespace {

double heading_of(const Eigen::Vector2d &v) { return std::atan2(v.y(), v.x()); }

// Our placer's top speed while it pulls the ball on the dribbler.
constexpr double kPullMaxSpeed_m_s = 0.6;
// A ball at a wall is pulled out until the placer fits behind it on the line to the target
// with this much room (m), towards a point this far inside what robot centres may use.
constexpr double kWallReleaseMarginM = 0.12;
constexpr double kWallStageM = 0.4;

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

double facing_error(double theta, const Eigen::Vector2d &u)
{
    return std::abs(wrap_angle(theta - heading_of(u)));
}

// Moves p out of the capsule (a, b, r): perpendicular to its axis (or along c->p at the ends).
Eigen::Vector2d push_out_of_capsule(const Eigen::Vector2d &p, const Eigen::Vector2d &a,
                                    const Eigen::Vector2d &b, double r)
{
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d on = a + t * ab;
    const Eigen::Vector2d d = p - on;
    if (d.norm() >= r) {
        return p;
    }
    const Eigen::Vector2d n =
        len2 > 0.0 ? Eigen::Vector2d(-ab.y(), ab.x()).normalized() : Eigen::Vector2d(0.0, 1.0);
    return on + unit_or(d, d.dot(n) >= 0.0 ? n : Eigen::Vector2d(-n)) * r;
}

Eigen::Vector2d closest_on_segment(const Eigen::Vector2d &a, const Eigen::Vector2d &b,
                                   const Eigen::Vector2d &p)
{
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return a + t * ab;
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
    case Role::Marker:
        return "marker";
    case Role::Substitute:
        return "substitute";
    case Role::Idle:
        return "idle";
    }
    return "?";
}

GoalRays goal_rays(const FieldGeometry &field, const Eigen::Vector2d &from)
{
    GoalRays g;
    g.from = from;
    const double gx = field.length_m / 2.0;
    g.in_front = from.x() < gx;
    const double post = field.goal_width_m / 2.0 - field.ball_radius_m;
    g.to_lo = Eigen::Vector2d(gx - from.x(), -post - from.y());
    g.to_hi = Eigen::Vector2d(gx - from.x(), post - from.y());
    if (g.in_front) {
        g.lo_rad = std::atan2(g.to_lo.y(), g.to_lo.x());
        g.hi_rad = std::atan2(g.to_hi.y(), g.to_hi.x());
    }
    return g;
}

namespace {

struct Gap {
    double lo, hi;
};

// best_shot's search: the widest open interval of the goal mouth between the opponents'
// discs (nullopt when none is open).
std::optional<Gap> widest_gap(const FieldGeometry &field, const GoalRays &g,
                              const std::vector<RobotView> &opponents)
{
    if (!g.in_front) {
        return std::nullopt;
    }
    // Open angular intervals of the goal mouth, narrowed by the ball's radius at the posts.
    // At most one more interval than opponents: on the stack (two buffers, swapped) for
    // any team of SSL size, on the heap only beyond that.
    constexpr std::size_t kStack = 24;
    std::array<Gap, 2 * kStack> stack_buf; // uninitialised: written before read
    std::vector<Gap> heap_buf;
    Gap *open = stack_buf.data();
    Gap *next = stack_buf.data() + kStack;
    if (opponents.size() + 1 > kStack) {
        heap_buf.resize(2 * (opponents.size() + 1));
        open = heap_buf.data();
        next = heap_buf.data() + opponents.size() + 1;
    }
    const Eigen::Vector2d &from = g.from;
    const Eigen::Vector2d &to_lo = g.to_lo;
    const Eigen::Vector2d &to_hi = g.to_hi;
    open[0] = {g.lo_rad, g.hi_rad};
    std::size_t n_open = 1;
    const double block_r = field.robot_radius_m + field.ball_radius_m;
    const double r2 = block_r * block_r;
    // An opponent whose disc lies wholly clockwise of the lower post's ray or
    // counter-clockwise of the upper one cannot narrow any interval (they all lie between
    // the posts): told by cross products, without its angles. Only when it is so by a
    // relative margin (1e-6 in sin^2) far beyond the rounding of the angles, and farther
    // than 2 block radii (asin well conditioned), so the result is the same as with the
    // angles.
    constexpr double kMargin = 1.0 + 1e-6;
    const double lo2 = r2 * to_lo.squaredNorm() * kMargin;
    const double hi2 = r2 * to_hi.squaredNorm() * kMargin;
    for (const auto &o : opponents) {
        const Eigen::Vector2d d = o.pos_m - from;
        if (d.x() <= -block_r || d.norm() < 1e-6) {
            continue; // behind the shooter
        }
        if (d.squaredNorm() > 4.0 * r2) {
            const double cross_hi = to_hi.x() * d.y() - to_hi.y() * d.x();
            if (cross_hi > 0.0 && to_hi.dot(d) > 0.0 && cross_hi * cross_hi > hi2) {
                continue;
            }
            const double cross_lo = to_lo.x() * d.y() - to_lo.y() * d.x();
            if (cross_lo < 0.0 && to_lo.dot(d) > 0.0 && cross_lo * cross_lo > lo2) {
                continue;
            }
        }
        const double c = heading_of(d);
        const double half = std::asin(std::min(1.0, block_r / d.norm()));
        std::size_t n_next = 0;
        for (std::size_t i = 0; i < n_open; ++i) {
            const double lo = open[i].lo, hi = open[i].hi;
            if (c + half <= lo || c - half >= hi) {
                next[n_next++] = {lo, hi};
                continue;
            }
            if (c - half > lo) {
                next[n_next++] = {lo, c - half};
            }
            if (c + half < hi) {
                next[n_next++] = {c + half, hi};
            }
        }
        std::swap(open, next);
        n_open = n_next;
    }
    const Gap *widest = std::max_element(
        open, open + n_open, [](const Gap &a, const Gap &b) { return a.hi - a.lo < b.hi - b.lo; });
    if (widest == open + n_open || widest->hi <= widest->lo) {
        return std::nullopt;
    }
    return *widest;
}

} // namespace

std::optional<ShotTarget> best_shot(const FieldGeometry &field, const GoalRays &rays,
                                    const std::vector<RobotView> &opponents)
{
    const auto widest = widest_gap(field, rays, opponents);
    if (!widest) {
        return std::nullopt;
    }
    const double gx = field.length_m / 2.0;
    const double mid = 0.5 * (widest->lo + widest->hi);
    const double y = rays.from.y() + std::tan(mid) * (gx - rays.from.x());
    // An edge no robot narrowed is the post's (the narrowed ones differ from it).
    return ShotTarget{Eigen::Vector2d(gx, y),    widest->hi - widest->lo,  widest->lo, widest->hi,
                      widest->lo == rays.lo_rad, widest->hi == rays.hi_rad};
}

std::optional<ShotTarget> best_shot(const FieldGeometry &field, const Eigen::Vector2d &from,
                                    const std::vector<RobotView> &opponents)
{
    return best_shot(field, goal_rays(field, from), opponents);
}

double shot_open_angle_rad(const FieldGeometry &field, const GoalRays &rays,
                           const std::vector<RobotView> &opponents)
{
    const auto widest = widest_gap(field, rays, opponents);
    return widest ? widest->hi - widest->lo : 0.0;
}

double shot_aim_rad(const ShotTarget &shot, double margin_rad)
{
    const double width = shot.hi_rad - shot.lo_rad;
    const double mid = 0.5 * (shot.lo_rad + shot.hi_rad);
    if (shot.lo_is_post == shot.hi_is_post || width < 4.0 * margin_rad) {
        return mid;
    }
    return shot.lo_is_post ? shot.lo_rad + margin_rad : shot.hi_rad - margin_rad;
}

bool heading_in_gap(const ShotTarget &shot, double heading_rad, double margin_rad)
{
    const double m = std::min(margin_rad, 0.25 * (shot.hi_rad - shot.lo_rad));
    // The gap's headings are those of rays towards +x (|angle| < pi/2): no wrap-around.
    const double h = wrap_angle(heading_rad);
    return h >= shot.lo_rad + m && h <= shot.hi_rad - m;
}

bool lane_clear(const FieldGeometry &field, const Eigen::Vector2d &a, const Eigen::Vector2d &b,
                const std::vector<RobotView> &opponents)
{
    const double r = field.robot_radius_m + field.ball_radius_m;
    return std::none_of(opponents.begin(), opponents.end(),
                        [&](const RobotView &o) { return segment_distance(a, b, o.pos_m) < r; });
}

double receive_score(const StrategyConfig &cfg, const GoalRays &rays, const Eigen::Vector2d &ball_m,
                     const std::vector<RobotView> &opponents)
{
    const FieldGeometry &f = cfg.field;
    const Eigen::Vector2d &p = rays.from;
    double score = 2.0 * shot_open_angle_rad(f, rays, opponents);
    if (lane_clear(f, ball_m, p, opponents)) {
        score += 0.3;
    } else {
        score -= 0.3;
    }
    double room = 1.0;
    for (const RobotView &o : opponents) {
        room = std::min(room, (o.pos_m - p).norm());
    }
    score += 0.3 * room;
    score -= 0.15 * std::abs((p - ball_m).norm() - 2.5);
    score += 0.05 * p.x();
    return score;
}

double receive_score(const StrategyConfig &cfg, const Eigen::Vector2d &p, const Eigen::Vector2d &ball_m,
                     const std::vector<RobotView> &opponents)
{
    return receive_score(cfg, goal_rays(cfg.field, p), ball_m, opponents);
}

std::optional<Eigen::Vector2d> standoff_direction(const FieldGeometry &field, const MotionMargins &margins,
                                                  const Eigen::Vector2d &ball_m, const Eigen::Vector2d &me_m,
                                                  const std::vector<Eigen::Vector2d> &others_m,
                                                  const Eigen::Vector2d &aim_dir, double spot_m,
                                                  double lane_m, double max_turn_rad, double min_x,
                                                  double roll_m)
{
    const Eigen::Vector2d bearing = unit_or(ball_m - me_m, unit_or(aim_dir, Eigen::Vector2d(1.0, 0.0)));
    const Eigen::Vector2d aim = unit_or(aim_dir, bearing);
    const double lane_r = field.robot_radius_m + field.ball_radius_m + 0.02;
    const double spot_r = 2.0 * field.robot_radius_m + 0.01;
    constexpr double kStep = 0.13; // about 7.5 degrees
    std::optional<Eigen::Vector2d> best;
    double best_score = -std::numeric_limits<double>::infinity();
    for (double a = -max_turn_rad; a <= max_turn_rad + 1e-9; a += kStep) {
        const Eigen::Vector2d d(std::cos(a) * bearing.x() - std::sin(a) * bearing.y(),
                                std::sin(a) * bearing.x() + std::cos(a) * bearing.y());
        if (d.x() < min_x) {
            continue;
        }
        const Eigen::Vector2d spot = ball_m - d * spot_m;
        const Eigen::Vector2d lane_end = ball_m + d * lane_m;
        bool blocked = false;
        for (const Eigen::Vector2d &o : others_m) {
            // Robots behind the ball (seen along d) are not in the lane: the ball rolls off them.
            const bool ahead = (o - ball_m).dot(d) > 0.0;
            blocked |=
                (ahead && segment_distance(ball_m, lane_end, o) < lane_r) || (o - spot).norm() < spot_r;
        }
        if (blocked || !reachable_kick_direction(field, margins, ball_m, d, spot_m, 0.0)) {
            continue;
        }
        // Inside the field where it stops rolling (not kicked out over a line).
        const Eigen::Vector2d end = ball_m + d * std::max(lane_m, roll_m);
        const double out = std::max(std::abs(end.x()) - field.half_length_m(), 0.0) +
                           std::max(std::abs(end.y()) - field.half_width_m(), 0.0);
        const double score = -0.6 * std::abs(a) + 0.4 * d.x() + 0.4 * d.dot(aim) - 2.0 * out;
        if (score > best_score) {
            best_score = score;
            best = d;
        }
    }
    return best;
}

Eigen::Vector2d keep_from_ball(const FieldGeometry &field, const MotionMargins &margins,
                               const Eigen::Vector2d &target_m, const Eigen::Vector2d &ball_m, double keep_m,
                               double margin_m, double opponent_margin_m)
{
    const double hx = field.half_length_m() + margins.runoff_m(field);
    const double hy = field.half_width_m() + margins.runoff_m(field);
    const auto usable = [&](const Eigen::Vector2d &p) {
        return std::abs(p.x()) <= hx && std::abs(p.y()) <= hy &&
               (margin_m < 0.0 || !field.in_defense_area(p, Side::Left, margin_m)) &&
               (opponent_margin_m < 0.0 || !field.in_defense_area(p, Side::Right, opponent_margin_m));
    };
    if ((target_m - ball_m).norm() >= keep_m - 1e-6) {
        return target_m;
    }
    constexpr int kAngles = 96;
    std::optional<Eigen::Vector2d> best;
    double best_d = std::numeric_limits<double>::infinity();
    for (const double extra : {0.02, 0.15, 0.3, 0.6, 1.0, 1.5}) {
        for (int k = 0; k < kAngles; ++k) {
            const double a = 2.0 * kPi * k / kAngles;
            const Eigen::Vector2d p = ball_m + (keep_m + extra) * Eigen::Vector2d(std::cos(a), std::sin(a));
            const double d = (p - target_m).norm();
            if (d < best_d && usable(p)) {
                best_d = d;
                best = p;
            }
        }
    }
    return best.value_or(target_m);
}

double StrategyModule::decel(const StrategyInput &in) const
{
    return in.ball_decel_m_s2 > 0.0 ? in.ball_decel_m_s2 : cfg_.ball_rolling_decel_m_s2;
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
    remember(in);
    substitutes(in, tasks);
    assign_roles(in, tasks);
    update_standoff(in);
    const FieldGeometry &f = cfg_.field;
    const GameState &g = in.game;
    const RuleNumbers &R = cfg_.rules;
    const double stop_clearance = R.stop_ball_distance_m + R.distance_margin_m;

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
            const double keep = R.free_kick_distance_m + R.distance_margin_m + R.kick_wait_margin_m;
            for (auto &t : tasks) {
                if (t.role == Role::Substitute) {
                    continue;
                }
                if (t.role == Role::Attacker) {
                    // Stand between the ball and our goal, at the legal distance.
                    const Eigen::Vector2d u =
                        unit_or(f.goal_centre(Side::Left) - in.ball_m, Eigen::Vector2d(-1.0, 0.0));
                    t.target_m = in.ball_m + u * keep;
                    t.target_theta_rad = heading_of(-u);
                    t.kick = KickKind::None;
                    t.dribbler = 0.0;
                    t.note = "block free kick";
                }
                t.ball_clearance_m = std::max(t.ball_clearance_m, keep);
                t.avoid_ball = true;
                t.target_m = push_out(t.target_m, in.ball_m, keep);
                if ((in.own[static_cast<size_t>(&t - tasks.data())].pos_m - in.ball_m).norm() <
                    R.kick_wait_slow_within_m) {
                    t.max_speed_m_s = std::min(t.max_speed_m_s, R.kick_wait_speed_m_s);
                }
            }
        }
        break;
    case Play::BallPlacement:
        placement(in, tasks);
        break;
    case Play::Stop:
        normal_play(in, tasks);
        for (auto &t : tasks) {
            if (t.role == Role::Substitute) {
                continue;
            }
            if (t.role == Role::Attacker) {
                const Eigen::Vector2d u =
                    unit_or(f.goal_centre(Side::Right) - in.ball_m, Eigen::Vector2d(1.0, 0.0));
                t.target_m = in.ball_m - u * stop_clearance;
                t.target_theta_rad = heading_of(u);
                t.note = "wait behind ball (stop)";
            }
            t.target_m = push_out(t.target_m, in.ball_m, stop_clearance);
            t.ball_clearance_m = stop_clearance;
            t.avoid_ball = true;
            t.kick = KickKind::None;
            t.dribbler = 0.0;
        }
        break;
    case Play::Running:
        normal_play(in, tasks);
        break;
    }
    keep_rules(in, tasks);
    return tasks;
}

void StrategyModule::remember(const StrategyInput &in)
{
    const GameState &g = in.game;
    // Dribbling: where the ball was when each robot's contact with it began (the rules
    // measure the ball's way from there). Contact: the breakbeam, or the ball seen within
    // touching distance and a margin (the referee's reading is 1.5 cm; pushed without the
    // beam, the ball was carried past the 1 m before).
    const double touch = cfg_.field.robot_radius_m + cfg_.field.ball_radius_m + 0.03;
    for (const RobotView &r : in.own) {
        if (r.has_ball || (r.pos_m - in.ball_m).norm() < touch) {
            dribble_start_.emplace(r.id, in.ball_m);
        } else {
            dribble_start_.erase(r.id);
        }
    }
    // Double touch: our restart (kick-off, free kick, penalty) went into play.
    const bool restart = last_ours_ && (last_play_ == Play::Kickoff || last_play_ == Play::FreeKick ||
                                        last_play_ == Play::Penalty);
    if (restart && g.play == Play::Running && attacker_id_ >= 0) {
        kicker_guard_id_ = attacker_id_;
        kicker_guard_since_s_ = in.t_s;
    }
    if (kicker_guard_id_ >= 0) {
        bool touched_by_other = false;
        const double touch = cfg_.field.robot_radius_m + cfg_.field.ball_radius_m + 0.03;
        for (const RobotView &r : in.own) {
            touched_by_other |= r.id != kicker_guard_id_ && (r.pos_m - in.ball_m).norm() < touch;
        }
        for (const RobotView &r : in.opponents) {
            touched_by_other |= (r.pos_m - in.ball_m).norm() < touch;
        }
        if (touched_by_other || g.play != Play::Running ||
            in.t_s - kicker_guard_since_s_ > cfg_.double_touch_guard_s) {
            kicker_guard_id_ = -1;
        }
    }
    // How long the ball has been in our defence area in running play (Keeper Held Ball).
    if (g.play == Play::Running && cfg_.field.in_defense_area(in.ball_m, Side::Left)) {
        if (ball_in_area_since_s_ < 0.0) {
            ball_in_area_since_s_ = in.t_s;
        }
    } else {
        ball_in_area_since_s_ = -1.0;
    }
    if (g.play != Play::BallPlacement) {
        placement_dir_ = Eigen::Vector2d::Zero();
        placement_left_ = false;
        placement_holding_ = false;
        placement_staging_ = false;
        placement_release_ = false;
    }
    last_play_ = g.play;
    last_ours_ = g.ours;
}

void StrategyModule::update_standoff(const StrategyInput &in)
{
    const RobotView *att = nullptr;
    for (const RobotView &r : in.own) {
        att = r.id == attacker_id_ ? &r : att;
    }
    const Eigen::Vector2d &b = in.ball_m;
    // Another robot at the ball too (an opponent pressing it, or one of ours in the way);
    // alone, the attacker gets behind the ball as usual.
    bool crowded = false;
    for (const RobotView &r : in.own) {
        crowded |= att != nullptr && r.id != att->id && (r.pos_m - b).norm() < cfg_.standoff_near_m;
    }
    for (const RobotView &r : in.opponents) {
        crowded |= (r.pos_m - b).norm() < cfg_.standoff_near_m;
    }
    const bool near = in.game.play == Play::Running && att != nullptr && crowded &&
                      (att->pos_m - b).norm() < cfg_.standoff_near_m && in.ball_vel_m_s.norm() < 0.5;
    if (standoff_active_) {
        const bool over = !near || att->id != standoff_robot_ || (b - standoff_anchor_).norm() > 0.25 ||
                          in.t_s - standoff_active_since_s_ > cfg_.standoff_for_s;
        if (!over) {
            return;
        }
        standoff_active_ = false;
        standoff_since_s_ = -1.0;
        standoff_dir_.reset();
    }
    if (!near) {
        standoff_since_s_ = -1.0;
        return;
    }
    if (standoff_since_s_ < 0.0 || (b - standoff_anchor_).norm() > cfg_.standoff_radius_m) {
        standoff_anchor_ = b;
        standoff_since_s_ = in.t_s;
        return;
    }
    if (in.t_s - standoff_since_s_ < cfg_.standoff_after_s) {
        return;
    }
    // The ball has not moved with our attacker at it: break the tie.
    const FieldGeometry &f = cfg_.field;
    std::vector<Eigen::Vector2d> others;
    for (const RobotView &r : in.own) {
        if (r.id != att->id) {
            others.push_back(r.pos_m);
        }
    }
    for (const RobotView &r : in.opponents) {
        others.push_back(r.pos_m);
    }
    standoff_active_ = true;
    standoff_active_since_s_ = in.t_s;
    standoff_robot_ = att->id;
    const double v = cfg_.standoff_kick_speed_m_s;
    standoff_dir_ = standoff_direction(f, cfg_.margins, b, att->pos_m, others, f.goal_centre(Side::Right) - b,
                                       f.robot_radius_m + f.ball_radius_m + 0.05, 0.6, 1.6, -0.3,
                                       0.5 * v * v / decel(in));
}

void StrategyModule::substitutes(const StrategyInput &in, std::vector<RobotTask> &tasks) const
{
    const int allowed = in.game.max_robots;
    if (allowed < 0 || static_cast<int>(tasks.size()) <= allowed) {
        return;
    }
    // The highest ids except the goalie leave, at the touch line in our half.
    const FieldGeometry &f = cfg_.field;
    int excess = static_cast<int>(tasks.size()) - allowed;
    for (size_t k = tasks.size(); k-- > 0 && excess > 0;) {
        RobotTask &t = tasks[k];
        if (t.id == in.game.goalie_id && allowed > 0) {
            continue;
        }
        const RobotView &me = in.own[k];
        const double side = me.pos_m.y() >= 0.0 ? 1.0 : -1.0;
        t.role = Role::Substitute;
        t.target_m = Eigen::Vector2d(std::clamp(me.pos_m.x(), -f.half_length_m() + 1.0, -0.3),
                                     side * (f.half_width_m() + cfg_.margins.runoff_m(f) - 0.01));
        t.target_theta_rad = me.theta_rad;
        t.max_speed_m_s =
            std::min(t.max_speed_m_s, cfg_.rules.stop_max_speed_m_s - cfg_.rules.speed_margin_m_s);
        t.note = "carded: off the field";
        --excess;
    }
}

void StrategyModule::assign_roles(const StrategyInput &in, std::vector<RobotTask> &tasks)
{
    std::vector<size_t> free;
    for (size_t i = 0; i < in.own.size(); ++i) {
        if (tasks[i].role == Role::Substitute) {
            continue;
        }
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
    // Attacker: the robot that reaches the ball first (on its predicted path), with
    // hysteresis so that roles do not flap; not our restart kicker before another robot
    // touched the ball (double touch).
    const FieldGeometry &f = cfg_.field;
    const double reach = f.robot_radius_m + f.ball_radius_m;
    auto time_of = [&](size_t i) {
        const Intercept ic =
            earliest_intercept(in.ball_m, in.ball_vel_m_s, decel(in), in.own[i].pos_m, in.own[i].vel_m_s,
                               cfg_.robot_max_speed_m_s * 0.8, cfg_.robot_max_acc_m_s2, reach);
        return ic.t_s + (in.own[i].id == kicker_guard_id_ ? 1e6 : 0.0);
    };
    std::vector<double> times(in.own.size(), 0.0);
    for (size_t i : free) {
        times[i] = time_of(i);
    }
    size_t best = free.front();
    for (size_t i : free) {
        if (times[i] < times[best]) {
            best = i;
        }
    }
    // Our placer keeps the ball longer: a placer swapped while it pulled the ball (it lost
    // it for a moment, another robot was nearer) started the placement over, and one ran
    // out of the rule's 30 s with the ball 0.12 m from the target.
    const double hysteresis = in.game.play == Play::BallPlacement && in.game.ours ? cfg_.placer_hysteresis
                                                                                  : cfg_.attacker_hysteresis;
    for (size_t i : free) {
        if (in.own[i].id == attacker_id_ && in.own[i].id != kicker_guard_id_ &&
            times[best] > hysteresis * times[i] - 0.05) {
            best = i;
        }
    }
    attacker_id_ = in.own[best].id;
    tasks[best].role = Role::Attacker;
    free.erase(std::find(free.begin(), free.end(), best));
    // The rest: defenders first (cfg_.defenders of three or more), then markers while opponents threaten in
    // our half, then supporters positioned for passes.
    const size_t n_def = free.size() >= 3
                             ? std::min(static_cast<size_t>(std::max(cfg_.defenders, 1)), free.size())
                             : std::min<size_t>(free.size(), 1);
    size_t threats = 0;
    const RobotView *nearest_opp = nullptr;
    for (const RobotView &o : in.opponents) {
        if (!nearest_opp || (o.pos_m - in.ball_m).norm() < (nearest_opp->pos_m - in.ball_m).norm()) {
            nearest_opp = &o;
        }
    }
    for (const RobotView &o : in.opponents) {
        threats +=
            (&o != nearest_opp && o.pos_m.x() < 0.0 && !f.in_defense_area(o.pos_m, Side::Left)) ? 1 : 0;
    }
    const size_t n_mark = in.ball_m.x() < 0.5 ? std::min(threats, free.size() - n_def) : 0;
    // Defenders: those nearest to our goal.
    const Eigen::Vector2d goal = f.goal_centre(Side::Left);
    std::stable_sort(free.begin(), free.end(), [&](size_t a, size_t b) {
        return (in.own[a].pos_m - goal).norm() < (in.own[b].pos_m - goal).norm();
    });
    for (size_t k = 0; k < free.size(); ++k) {
        tasks[free[k]].role =
            k < n_def ? Role::Defender : (k < n_def + n_mark ? Role::Marker : Role::SupportAttacker);
    }
}

void StrategyModule::normal_play(const StrategyInput &in, std::vector<RobotTask> &tasks)
{
    for (size_t i = 0; i < tasks.size(); ++i) {
        RobotTask &t = tasks[i];
        t.ball_clearance_m = cfg_.field.robot_radius_m + cfg_.field.ball_radius_m + 0.05;
        if (t.role == Role::Goalie) {
            goalie_task(in, t);
        }
    }
    defender_tasks(in, tasks);
    marker_tasks(in, tasks);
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
    const double reach = f.robot_radius_m + f.ball_radius_m;
    // A shot: the predicted path crosses our goal line between the posts (and a bit).
    const auto at_goal = crossing_x(b, v, decel(in), goal.x());
    if (v.x() < -0.3 && at_goal && std::abs(at_goal->y_m) < f.goal_width_m / 2.0 + 0.15 && b.x() > line_x) {
        const auto at_line = crossing_x(b, v, decel(in), line_x);
        const double y = at_line ? at_line->y_m : at_goal->y_m;
        t.target_m = Eigen::Vector2d(line_x, std::clamp(y, -max_y, max_y));
        t.target_theta_rad = heading_of(-v);
        t.kick = KickKind::Chip; // a saved ball goes away at once
        t.kick_speed_m_s = 3.0;
        t.dribbler = 0.0;
        t.note = "intercept shot";
        return;
    }
    // A slow ball in our defence area, no opponent near it: clear it (the goalie leaves
    // its line only then, and only inside the area). With an opponent near, once the ball
    // has lain there keeper_clear_after_s: nobody else may play it there, and at 10 s the
    // controller calls Keeper Held Ball (seen in matches: the ball lay by the area's
    // edge, an opponent beside it, until the call).
    bool opponent_near = false;
    for (const RobotView &o : in.opponents) {
        opponent_near |= (o.pos_m - b).norm() < 0.4;
    }
    const bool lying =
        ball_in_area_since_s_ >= 0.0 && in.t_s - ball_in_area_since_s_ >= cfg_.keeper_clear_after_s;
    if (f.in_defense_area(b, Side::Left) && v.norm() < 0.5 && (!opponent_near || lying)) {
        Eigen::Vector2d u = unit_or(b - goal, Eigen::Vector2d(1.0, 0.0));
        if (const auto d = reachable_kick_direction(f, cfg_.margins, b, u, reach + 0.06, 1.2)) {
            u = *d;
        }
        t.target_theta_rad = heading_of(u);
        const Eigen::Vector2d rel = t.target_m - b;
        const bool lined_up = rel.dot(-u) > 0.0 && std::abs(rel.dot(Eigen::Vector2d(-u.y(), u.x()))) < 0.05;
        t.target_m =
            lined_up ? Eigen::Vector2d(b - u * (reach - 0.02)) : Eigen::Vector2d(b - u * (reach + 0.06));
        t.avoid_ball = !lined_up;
        t.dribbler = 0.3;
        t.kick = KickKind::Chip;
        t.kick_speed_m_s = 4.0;
        t.note = "clear ball";
        return;
    }
    // Cover: on the line from the ball to the goal centre, at the goalie's line.
    const double dx = std::max(b.x() - goal.x(), 0.05);
    const double y = (b.y() - goal.y()) * (line_x - goal.x()) / dx;
    t.target_m = Eigen::Vector2d(line_x, std::clamp(y, -max_y, max_y));
    t.note = "cover goal";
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
    // Cover the shot angle: defender k stands where the ray from the ball's predicted
    // position (0.3 s ahead) to point k of the goal mouth leaves the defence area, just
    // outside it by the strategy's target clearance.
    const Eigen::Vector2d b = ball_position_at(in.ball_m, in.ball_vel_m_s, decel(in), 0.3);
    const Eigen::Vector2d goal = f.goal_centre(Side::Left);
    const double margin = cfg_.margins.target_clearance_m(f);
    const size_t n = who.size();
    std::vector<Eigen::Vector2d> spots;
    for (size_t k = 0; k < n; ++k) {
        const double share = n == 1 ? 0.0 : (static_cast<double>(k) + 0.5) / static_cast<double>(n) - 0.5;
        const Eigen::Vector2d g(goal.x(), share * f.goal_width_m * 0.8);
        const Eigen::Vector2d towards = b.x() > goal.x() + 0.05 ? b : Eigen::Vector2d(goal.x() + 2.0, b.y());
        spots.push_back(defense_area_exit(f, g, towards, margin));
    }
    // At least a robot diameter and a bit apart, sideways to the ball.
    const double spread = 2.0 * f.robot_radius_m + 0.04;
    for (size_t k = 1; k < spots.size(); ++k) {
        const Eigen::Vector2d d = spots[k] - spots[k - 1];
        if (d.norm() < spread) {
            const Eigen::Vector2d u = unit_or(b - goal, Eigen::Vector2d(1.0, 0.0));
            const Eigen::Vector2d side(-u.y(), u.x());
            const Eigen::Vector2d mid = 0.5 * (spots[k] + spots[k - 1]);
            const double sgn = d.dot(side) >= 0.0 ? 1.0 : -1.0;
            spots[k - 1] = push_out_of_defense_area(f, mid - sgn * side * spread / 2.0, Side::Left, margin);
            spots[k] = push_out_of_defense_area(f, mid + sgn * side * spread / 2.0, Side::Left, margin);
        }
    }
    // Nearest robot to each spot, greedily over all pairs.
    std::vector<bool> used_robot(n, false), used_spot(n, false);
    for (size_t m = 0; m < n; ++m) {
        double best = std::numeric_limits<double>::infinity();
        size_t br = 0, bs = 0;
        for (size_t r = 0; r < n; ++r) {
            for (size_t sp = 0; sp < n; ++sp) {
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

void StrategyModule::marker_tasks(const StrategyInput &in, std::vector<RobotTask> &tasks) const
{
    const FieldGeometry &f = cfg_.field;
    const Eigen::Vector2d goal = f.goal_centre(Side::Left);
    // The threats: opponents in our half, nearest to our goal first, except the one at the ball.
    std::vector<const RobotView *> threats;
    const RobotView *at_ball = nullptr;
    for (const RobotView &o : in.opponents) {
        if (!at_ball || (o.pos_m - in.ball_m).norm() < (at_ball->pos_m - in.ball_m).norm()) {
            at_ball = &o;
        }
    }
    for (const RobotView &o : in.opponents) {
        if (&o != at_ball && o.pos_m.x() < 0.0 && !f.in_defense_area(o.pos_m, Side::Left)) {
            threats.push_back(&o);
        }
    }
    std::sort(threats.begin(), threats.end(), [&](const RobotView *a, const RobotView *b) {
        return (a->pos_m - goal).norm() < (b->pos_m - goal).norm();
    });
    size_t k = 0;
    for (size_t i = 0; i < tasks.size(); ++i) {
        RobotTask &t = tasks[i];
        if (t.role != Role::Marker) {
            continue;
        }
        if (k >= threats.size()) {
            t.role = Role::SupportAttacker;
            continue;
        }
        const Eigen::Vector2d o = threats[k++]->pos_m;
        // Goal side of the opponent, leaning towards the ball: blocks the pass and the shot.
        const Eigen::Vector2d to_goal = unit_or(goal - o, Eigen::Vector2d(-1.0, 0.0));
        const Eigen::Vector2d to_ball = unit_or(in.ball_m - o, to_goal);
        const Eigen::Vector2d u = unit_or(to_goal + to_ball, to_goal);
        t.target_m = push_out_of_defense_area(f, o + u * (2.0 * f.robot_radius_m + 0.15), Side::Left,
                                              cfg_.margins.target_clearance_m(f));
        t.target_theta_rad = heading_of(in.ball_m - t.target_m);
        t.note = "mark";
    }
}

void StrategyModule::support_tasks(const StrategyInput &in, std::vector<RobotTask> &tasks)
{
    const FieldGeometry &f = cfg_.field;
    // Candidate spots on a 0.5 m grid in the field, clear of both defence areas (they
    // depend on the configuration only: built once).
    std::vector<Eigen::Vector2d> &grid = support_grid_;
    if (!support_grid_built_) {
        for (double x = -1.0; x <= f.half_length_m() - 0.4; x += 0.5) {
            for (double y = -f.half_width_m() + 0.4; y <= f.half_width_m() - 0.4 + 1e-9; y += 0.5) {
                const Eigen::Vector2d p(x, y);
                if (!f.in_defense_area(p, Side::Right, cfg_.margins.target_clearance_m(f) + 0.2)) {
                    grid.push_back(p);
                    support_rays_.push_back(goal_rays(f, p));
                }
            }
        }
        support_grid_built_ = true;
    }
    // Each spot's receive score is the same for every supporter of this frame: computed
    // once, when the first supporter asks (the buffer is the module's, reused).
    bool scored = false;
    std::vector<Eigen::Vector2d> taken;
    for (size_t i = 0; i < tasks.size(); ++i) {
        if (tasks[i].role == Role::Attacker) {
            taken.push_back(in.ball_m);
        }
    }
    for (size_t i = 0; i < tasks.size(); ++i) {
        RobotTask &t = tasks[i];
        if (t.role != Role::SupportAttacker) {
            continue;
        }
        auto taken_penalty = [&](const Eigen::Vector2d &p, double s) {
            for (const Eigen::Vector2d &q : taken) {
                s -= (p - q).norm() < 1.2 ? 1.0 : 0.0;
            }
            return s;
        };
        auto score = [&](const Eigen::Vector2d &p) {
            return taken_penalty(p, receive_score(cfg_, p, in.ball_m, in.opponents));
        };
        if (!scored) {
            support_score_.resize(grid.size());
            for (std::size_t g = 0; g < grid.size(); ++g) {
                support_score_[g] = receive_score(cfg_, support_rays_[g], in.ball_m, in.opponents);
            }
            scored = true;
        }
        Eigen::Vector2d best = grid.empty() ? in.own[i].pos_m : grid.front();
        double best_s = -std::numeric_limits<double>::infinity();
        for (std::size_t g = 0; g < grid.size(); ++g) {
            const double s = taken_penalty(grid[g], support_score_[g]);
            if (s > best_s) {
                best_s = s;
                best = grid[g];
            }
        }
        // Hysteresis: keep the previous spot unless the new one is clearly better.
        const auto prev = support_spot_.find(t.id);
        if (prev != support_spot_.end() && score(prev->second) + 0.15 >= best_s) {
            best = prev->second;
        }
        support_spot_[t.id] = best;
        taken.push_back(best);
        t.target_m = best;
        t.target_theta_rad = heading_of(in.ball_m - best);
        t.note = "get open";
    }
}

void StrategyModule::attacker_task(const StrategyInput &in, const RobotView &me,
                                   const std::vector<RobotTask> &tasks, RobotTask &t, bool may_shoot) const
{
    const FieldGeometry &f = cfg_.field;
    const Eigen::Vector2d &b = in.ball_m;
    const Eigen::Vector2d &v = in.ball_vel_m_s;
    const double reach = f.robot_radius_m + f.ball_radius_m;
    const double hold = reach - 0.02; // robot centre to the ball's centre when it touches the dribbler

    // A moving ball (a pass, a rebound, an opponent's kick): meet it at the earliest
    // point of its path we reach, facing it, dribbler on (receiving). Not our own shot
    // on its way into the goal.
    const auto into_goal = crossing_x(b, v, decel(in), f.half_length_m());
    const bool our_shot = into_goal && std::abs(into_goal->y_m) < f.goal_width_m / 2.0;
    // Not a ball we already touch: chasing it as a moving ball kept pushing it along past
    // the legal dribbling distance (the possession logic below kicks or lets go in time).
    const bool in_contact = dribble_start_.find(me.id) != dribble_start_.end();
    if (v.norm() > cfg_.moving_ball_m_s && !me.has_ball && !in_contact && !our_shot) {
        const Intercept ic =
            earliest_intercept(b, v, decel(in), me.pos_m, me.vel_m_s, cfg_.robot_max_speed_m_s * 0.8,
                               cfg_.robot_max_acc_m_s2, hold);
        if (!ic.ball_stopped) {
            t.target_m = ic.robot_m;
            t.target_theta_rad = heading_of(-v);
            t.avoid_ball = false;
            t.dribbler = 1.0;
            t.kick = KickKind::None;
            t.note = v.dot(me.pos_m - b) > 0.0 ? "receive" : "intercept";
            return;
        }
    }

    // Where to send the ball: an open shot; else a pass (flat on a clear lane, chipped
    // over a robot near the ball); else a chip at goal or forward.
    Eigen::Vector2d aim = f.goal_centre(Side::Right);
    KickKind kick = KickKind::Chip;
    double speed = 3.0;
    const auto shot = best_shot(f, b, in.opponents);
    auto chip_over = [&](const Eigen::Vector2d &to) -> std::optional<double> {
        // The first opponent near the line: clear it, land well before `to`.
        const Eigen::Vector2d u = unit_or(to - b, Eigen::Vector2d(1.0, 0.0));
        const double len = (to - b).norm();
        double first = std::numeric_limits<double>::infinity();
        for (const RobotView &o : in.opponents) {
            const double along = (o.pos_m - b).dot(u);
            const double lateral = std::abs((o.pos_m - b).dot(Eigen::Vector2d(-u.y(), u.x())));
            if (along > 0.0 && along < len && lateral < f.robot_radius_m + f.ball_radius_m) {
                first = std::min(first, along);
            }
        }
        if (!std::isfinite(first)) {
            return std::nullopt;
        }
        return chip_speed_m_s(first - f.robot_radius_m, first + f.robot_radius_m,
                              f.robot_height_m + f.ball_radius_m,
                              std::max(len - 0.5, first + f.robot_radius_m + 0.1), cfg_.chip_angle_rad,
                              cfg_.max_chip_speed_m_s);
    };
    // A shot goes at the rules' top speed less the margin, towards the corner away from
    // the robot that bounds the gap (shot_aim_rad); it is fired only with the heading
    // inside the gap (below).
    const double shot_speed =
        std::min(cfg_.shot_speed_m_s, cfg_.rules.max_ball_speed_m_s - cfg_.rules.speed_margin_m_s);
    const auto shot_point = [&](const ShotTarget &s) {
        const double a = shot_aim_rad(s, cfg_.shot_post_margin_rad);
        return Eigen::Vector2d(f.half_length_m(), b.y() + std::tan(a) * (f.half_length_m() - b.x()));
    };
    bool shooting = false;
    if (may_shoot && shot && shot->open_angle_rad >= cfg_.shoot_min_open_rad) {
        aim = shot_point(*shot);
        kick = KickKind::Flat;
        speed = shot_speed;
        shooting = true;
        t.note = "shoot";
    } else {
        double best_open = -1.0;
        std::optional<double> best_chip;
        for (size_t j = 0; j < tasks.size(); ++j) {
            if (tasks[j].role != Role::SupportAttacker && tasks[j].role != Role::Marker) {
                continue;
            }
            const Eigen::Vector2d &mate = in.own[j].pos_m;
            if ((mate - b).norm() < 0.8) {
                continue;
            }
            const bool clear = lane_clear(f, b, mate, in.opponents);
            const std::optional<double> chip = clear ? std::nullopt : chip_over(mate);
            if (!clear && !chip) {
                continue;
            }
            const auto mate_shot = best_shot(f, mate, in.opponents);
            const double open = (mate_shot ? mate_shot->open_angle_rad : 0.0) + (clear ? 0.1 : 0.0);
            if (open > best_open) {
                best_open = open;
                aim = mate;
                best_chip = chip;
            }
        }
        if (best_open >= 0.0) {
            if (best_chip) {
                kick = KickKind::Chip;
                speed = *best_chip;
                t.note = "chip pass";
            } else {
                kick = KickKind::Flat;
                speed = pass_speed_m_s((aim - b).norm(), cfg_.pass_arrival_speed_m_s, decel(in),
                                       cfg_.max_kick_speed_m_s);
                t.note = "pass";
            }
        } else if (may_shoot && shot) {
            aim = shot_point(*shot); // a narrow gap: better than nothing
            kick = KickKind::Flat;
            speed = shot_speed;
            shooting = true;
            t.note = "shoot (narrow)";
        } else if (const auto c = may_shoot ? chip_over(aim) : std::nullopt) {
            kick = KickKind::Chip;
            speed = *c;
            t.note = "chip at goal";
        } else {
            aim = Eigen::Vector2d(std::min(b.x() + 2.0, f.half_length_m() - f.defense_depth_m - 0.5),
                                  0.5 * b.y());
            kick = KickKind::Chip;
            speed = std::min(cfg_.max_chip_speed_m_s, 3.5);
            t.note = may_shoot ? "chip forward" : "chip forward (indirect)";
        }
    }
    Eigen::Vector2d u = unit_or(aim - b, Eigen::Vector2d(1.0, 0.0));

    // A ball on a line, in a corner or against a wall: kick it from the field side (the
    // direction turned as little as needed); if no direction reaches, pull it back off
    // the wall with the dribbler.
    const auto dir = reachable_kick_direction(f, cfg_.margins, b, u, reach + 0.06, 1.2);
    if (!dir) {
        const Eigen::Vector2d inward = inward_direction(f, b);
        const Eigen::Vector2d rel = me.pos_m - b;
        const bool in_front = rel.dot(inward) > 0.0 &&
                              std::abs(rel.dot(Eigen::Vector2d(-inward.y(), inward.x()))) < 0.05 &&
                              facing_error(me.theta_rad, -inward) < 0.2;
        t.target_theta_rad = heading_of(-inward);
        t.kick = KickKind::None;
        t.dribbler = 1.0;
        if (me.has_ball) {
            t.target_m = b + inward * (hold + 0.45);
            t.avoid_ball = false;
            t.max_speed_m_s = 1.0;
            t.note = "recover: pull the ball off the wall";
        } else if (in_front) {
            t.target_m = b + inward * (hold - 0.02);
            t.avoid_ball = false;
            t.max_speed_m_s = 1.0;
            t.note = "recover: take the ball at the wall";
        } else {
            t.target_m = b + inward * (reach + 0.08);
            t.avoid_ball = true;
            t.note = "recover: approach from the field side";
        }
        return;
    }
    if (facing_error(heading_of(*dir), u) > 0.3) {
        // Turned away from the aim: free the ball softly along the wall instead.
        kick = KickKind::Flat;
        speed = 2.0;
        shooting = false;
        t.note += " (along the wall)";
    }
    u = *dir;

    // The stand-off tie-breaker (update_standoff): the ball has not moved for a while with
    // us at it (two attackers pressing it from opposite sides, each in the other's way, or
    // boxed in by robots the planner keeps us off): kick it aside from where we stand, in
    // the freest direction near our bearing, driving onto it through the robots at it;
    // with no free direction, take it on the dribbler and pull it back.
    if (standoff_active_ && standoff_robot_ == me.id) {
        t.ignore_robots_near_ball_m = 0.4;
        t.kick_on_breakbeam = true;
        if (standoff_dir_) {
            const Eigen::Vector2d d = *standoff_dir_;
            const Eigen::Vector2d rel = me.pos_m - b;
            const double along = rel.dot(-d);
            const double lateral = std::abs(rel.dot(Eigen::Vector2d(-d.y(), d.x())));
            const double err = facing_error(me.theta_rad, d);
            t.target_theta_rad = heading_of(d);
            if (me.has_ball || (along > 0.0 && lateral < 0.07 && err < 0.35)) {
                t.target_m = b - d * (reach - 0.02);
                t.avoid_ball = false;
                t.dribbler = 0.3;
                t.max_speed_m_s = std::min(t.max_speed_m_s, 0.8);
                // Towards the aim chosen above (the shot or the pass is free now): that kick.
                const bool at_aim = facing_error(heading_of(d), u) < 0.2;
                t.kick = err < 0.3 ? (at_aim ? kick : KickKind::Flat) : KickKind::None;
                t.kick_speed_m_s =
                    std::min(at_aim ? speed : cfg_.standoff_kick_speed_m_s, cfg_.max_kick_speed_m_s);
                t.note = at_aim ? "stand-off: kick at the aim" : "stand-off: kick aside";
            } else {
                t.target_m = b - d * (reach + 0.05);
                t.avoid_ball = true;
                t.dribbler = 0.0;
                t.kick = KickKind::None;
                t.max_speed_m_s = std::min(t.max_speed_m_s, 1.0);
                t.note = "stand-off: to the free side";
            }
            return;
        }
        const Eigen::Vector2d heading(std::cos(me.theta_rad), std::sin(me.theta_rad));
        t.kick = KickKind::None;
        t.dribbler = 1.0;
        t.avoid_ball = false;
        t.max_speed_m_s = std::min(t.max_speed_m_s, 0.5);
        if (me.has_ball || in_contact) {
            t.target_m = me.pos_m - heading * 0.3;
            t.target_theta_rad = me.theta_rad;
            t.straight_only = true;
            t.note = "stand-off: pull the ball back";
        } else {
            const Eigen::Vector2d bearing = unit_or(b - me.pos_m, heading);
            t.target_m = b - bearing * (reach - 0.02);
            t.target_theta_rad = heading_of(bearing);
            t.note = "stand-off: take the ball";
        }
        return;
    }

    // The spot behind the ball taken by an opponent (both attackers at the ball, each in
    // the other's spot: the ball lay still until the controller's No Progress, seen in
    // matches): poke it from where we stand, unless that sends it towards our goal.
    const auto taken_by_opponent = [&](const Eigen::Vector2d &p) {
        for (const RobotView &o : in.opponents) {
            if ((o.pos_m - p).norm() < 2.0 * f.robot_radius_m + 0.02) {
                return true;
            }
        }
        return false;
    };
    const Eigen::Vector2d poke = unit_or(b - me.pos_m, u);
    if (taken_by_opponent(b - u * (reach + 0.06)) && (me.pos_m - b).norm() < 0.4 && poke.x() > -0.3 &&
        !taken_by_opponent(b + poke * (reach + 0.02)) &&
        reachable_kick_direction(f, cfg_.margins, b, poke, reach + 0.06, 0.0)) {
        u = poke;
        kick = KickKind::Flat;
        speed = std::min(speed, 3.0);
        shooting = false;
        t.note += " (spot taken: poke)";
    }

    // Shots go at their own speed, the rest at most max_kick_speed_m_s.
    const double kick_cap = shooting ? shot_speed : cfg_.max_kick_speed_m_s;
    const Eigen::Vector2d behind = b - u * (reach + 0.06);
    const Eigen::Vector2d rel = me.pos_m - b;
    const double along = rel.dot(-u); // how far behind the ball
    const double lateral = std::abs(rel.dot(Eigen::Vector2d(-u.y(), u.x())));
    const double facing_err = facing_error(me.theta_rad, u);
    t.target_theta_rad = heading_of(u);
    // Dribbling: how far we carried the ball since possession began.
    const auto start = dribble_start_.find(me.id);
    const double dribbled = start != dribble_start_.end() ? (b - start->second).norm() : 0.0;
    if (start != dribble_start_.end() && dribbled > cfg_.dribble_limit_m) {
        // Near the legal limit: kick now if roughly facing the aim, else let go.
        t.target_m = me.pos_m;
        t.avoid_ball = false;
        if (facing_err < 0.8) {
            t.kick = kick;
            t.kick_speed_m_s = std::min(speed, kick_cap);
            t.dribbler = 0.3;
        } else {
            t.kick = KickKind::None;
            t.dribbler = 0.0;
        }
        t.note += " (dribble limit)";
        return;
    }
    if (me.has_ball && facing_err > 0.3) {
        // Turn on the spot with the ball on the dribbler.
        t.target_m = me.pos_m;
        t.avoid_ball = false;
        t.dribbler = 1.0;
        t.kick = KickKind::None;
        t.note += " (turn with ball)";
        return;
    }
    if (me.has_ball || (along > 0.0 && lateral < 0.04 && facing_err < 0.15)) {
        // Lined up: drive onto the ball; the kicker fires when the breakbeam sees it and
        // we face the aim.
        t.target_m = b - u * (reach - 0.01);
        t.avoid_ball = false;
        t.dribbler = 0.5;
        t.max_speed_m_s = std::min(t.max_speed_m_s, 0.8); // meet the ball gently
        // A shot only with the heading inside the gap (0.12 rad off the aim, the old
        // tolerance, is about the whole gap seen from 3 m); other kicks within 0.12 rad.
        const bool fire = shooting ? (heading_in_gap(*shot, me.theta_rad, cfg_.shot_fire_margin_rad) ||
                                      facing_err < cfg_.shot_fire_margin_rad)
                                   : facing_err < 0.12;
        t.kick = fire ? kick : KickKind::None;
        t.kick_speed_m_s = std::min(speed, kick_cap);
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
    const double keep = f.center_circle_radius_m + f.robot_radius_m + cfg_.rules.distance_margin_m;
    const double reach = f.robot_radius_m + f.ball_radius_m;
    // Own half, outside the centre circle; our kicker close behind the ball. The referee
    // does not move robots: each takes its spot itself.
    const std::vector<Eigen::Vector2d> spots = {{-keep, 0.0}, {-1.2, 1.2}, {-1.2, -1.2}, {-2.2, 0.6},
                                                {-2.2, -0.6}, {-1.0, 2.0}, {-1.0, -2.0}, {-3.0, 1.5},
                                                {-3.0, -1.5}, {-0.5, 2.6}, {-0.5, -2.6}};
    size_t k = 1;
    for (size_t i = 0; i < tasks.size(); ++i) {
        RobotTask &t = tasks[i];
        if (t.role == Role::Substitute) {
            continue;
        }
        t.kick = KickKind::None;
        t.dribbler = 0.0;
        t.avoid_ball = true;
        t.ball_clearance_m = keep;
        if (t.role == Role::Goalie) {
            goalie_task(in, t);
            t.kick = KickKind::None;
            continue;
        }
        if (t.role == Role::Attacker) {
            t.target_m = ours ? Eigen::Vector2d(in.ball_m.x() - (reach + 0.1), in.ball_m.y()) : spots[0];
            t.ball_clearance_m = ours ? reach + 0.05 : keep;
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
    const RuleNumbers &R = cfg_.rules;
    const bool ours = in.game.ours;
    // The mark in front of the goal attacked: theirs (+x) for our penalty, ours otherwise.
    const Eigen::Vector2d mark = f.penalty_mark(ours ? Side::Right : Side::Left);
    const double reach = f.robot_radius_m + f.ball_radius_m;
    // Everyone but the kicker and the defending keeper stays behind the mark (seen from
    // the goal attacked) by the rule's distance and a margin.
    const double behind_x =
        mark.x() + (ours ? -1.0 : 1.0) * (R.penalty_behind_mark_m + f.robot_radius_m + R.distance_margin_m);
    double y = -1.5;
    for (size_t i = 0; i < tasks.size(); ++i) {
        RobotTask &t = tasks[i];
        if (t.role == Role::Substitute) {
            continue;
        }
        t.kick = KickKind::None;
        t.dribbler = 0.0;
        if (t.role == Role::Goalie) {
            if (ours) {
                t.target_m = Eigen::Vector2d(f.goal_centre(Side::Left).x() + f.robot_radius_m + 0.05, 0.0);
                t.avoid_defense_areas = false;
                t.note = "goalie (our penalty)";
            } else {
                goalie_task(in, t);
                t.kick = KickKind::None;
                // On the goal line (within a robot radius) until the kick.
                t.target_m.x() = f.goal_centre(Side::Left).x() + 0.03;
                t.note = "goalie on the line (penalty)";
            }
            continue;
        }
        if (ours && t.role == Role::Attacker) {
            if (in.game.play == Play::Penalty) {
                attacker_task(in, in.own[i], tasks, t, true);
            } else {
                t.target_m = in.ball_m - Eigen::Vector2d(reach + 0.1, 0.0);
                t.target_theta_rad = 0.0;
                t.ball_clearance_m = reach + 0.05;
                t.note = "penalty kicker";
            }
            continue;
        }
        t.target_m = Eigen::Vector2d(behind_x, y);
        t.target_theta_rad = ours ? 0.0 : kPi;
        t.note = "penalty: behind the mark";
        y += 0.6;
    }
}

void StrategyModule::placer_task(const StrategyInput &in, const RobotView &me, RobotTask &t)
{
    const FieldGeometry &f = cfg_.field;
    const RuleNumbers &R = cfg_.rules;
    const Eigen::Vector2d &b = in.ball_m;
    const Eigen::Vector2d target = in.game.placement_target_m;
    const double reach = f.robot_radius_m + f.ball_radius_m;
    const double hold = reach - 0.02; // robot centre to ball centre with the ball on the dribbler
    // A ball at a wall (or in a corner) that the robot cannot get behind on the line to
    // the target (its centre would have to be beyond the wall) is first pulled straight
    // out, away from the wall, and let go there; then it is fetched afresh on the line.
    // (Fetched from beside it, the robot only nudged it along the wall, away from the
    // target, until the 30 s ran out: seen in twenty-seed matches, both teams in turn.)
    const double runoff = cfg_.margins.runoff_m(f);
    const auto usable_within = [&](const Eigen::Vector2d &q, double margin) {
        return std::abs(q.x()) <= f.half_length_m() + runoff - margin &&
               std::abs(q.y()) <= f.half_width_m() + runoff - margin;
    };
    // Where a rolling ball comes to rest (within the walls).
    const double v_ball = in.ball_vel_m_s.norm();
    const double decel = in.ball_decel_m_s2 > 0.0 ? in.ball_decel_m_s2 : cfg_.ball_rolling_decel_m_s2;
    Eigen::Vector2d stops_at =
        b + in.ball_vel_m_s * std::min(v_ball / (2.0 * decel), 1.0 / std::max(v_ball, 1e-9));
    stops_at.x() = std::clamp(stops_at.x(), -f.half_length_m() - f.boundary_width_m + f.ball_radius_m,
                              f.half_length_m() + f.boundary_width_m - f.ball_radius_m);
    stops_at.y() = std::clamp(stops_at.y(), -f.half_width_m() - f.boundary_width_m + f.ball_radius_m,
                              f.half_width_m() + f.boundary_width_m - f.ball_radius_m);
    const Eigen::Vector2d to_target = unit_or(target - b, Eigen::Vector2d(1.0, 0.0));
    const Eigen::Vector2d spot_on_line = b + to_target * (reach + 0.08);
    const bool was_staging = placement_staging_;
    placement_staging_ = (target - b).norm() > R.placement_tolerance_m &&
                         !usable_within(spot_on_line, was_staging ? kWallReleaseMarginM : 0.0);
    if (was_staging && !placement_staging_ && placement_holding_) {
        placement_release_ = true; // out of the wall's way: let go and take it afresh
    }
    Eigen::Vector2d goal = target;
    if (placement_staging_) {
        const double in_x = f.half_length_m() + runoff - kWallStageM;
        const double in_y = f.half_width_m() + runoff - kWallStageM;
        goal = Eigen::Vector2d(std::clamp(b.x(), -in_x, in_x), std::clamp(b.y(), -in_y, in_y));
    }
    const double d = (goal - b).norm();
    // The ball is pulled: the robot stands between ball and target facing the ball and
    // drives backwards, the dribbler's backspin drawing the ball after it. (Pushed, the
    // ball rolls off the dribbler to the side whenever the robot turns or brakes; pulled,
    // a lateral error makes the ball trail behind the robot, which is stable.) The
    // direction is frozen once the ball is taken, so the robot does not turn with it.
    // Holding the ball: from the breakbeam on while the ball is seen at the dribbler (the
    // beam flickers while the ball is drawn along, and braking for a lost beam lets the
    // ball roll on into the robot).
    const Eigen::Vector2d heading(std::cos(me.theta_rad), std::sin(me.theta_rad));
    const Eigen::Vector2d to_ball = b - me.pos_m;
    const double ahead = to_ball.dot(heading);
    const bool at_dribbler = ahead > 0.0 && ahead < reach + 0.03 &&
                             std::abs(to_ball.dot(Eigen::Vector2d(-heading.y(), heading.x()))) < 0.06;
    if (placement_release_ && (me.pos_m - b).norm() > reach + 0.04) {
        placement_release_ = false; // clear of the ball again
    }
    placement_holding_ = !placement_release_ && (me.has_ball || (placement_holding_ && at_dribbler));
    const bool holding = placement_holding_;
    if (!holding && d > 0.03) {
        placement_dir_ = unit_or(goal - b, unit_or(b - me.pos_m, Eigen::Vector2d(1.0, 0.0)));
    } else if (placement_dir_.squaredNorm() < 0.5) {
        placement_dir_ = unit_or(goal - b, Eigen::Vector2d(1.0, 0.0));
    }
    const Eigen::Vector2d u = placement_dir_;
    const Eigen::Vector2d face = -u; // the robot faces the ball, its back to the target
    const Eigen::Vector2d rel = me.pos_m - b;
    const double along = rel.dot(u); // how far on the target side of the ball
    const double lateral = std::abs(rel.dot(Eigen::Vector2d(-u.y(), u.x())));
    const bool lined_up = along > 0.0 && lateral < 0.04 && facing_error(me.theta_rad, face) < 0.2;
    if (lined_up && !holding) {
        placement_release_ = false; // on the line to the target: take it again
    }
    // Within the tolerance (less a margin) and still: leave it, do not fiddle.
    // A slow ball not on the dribbler counts by where it stops (chased, it was pushed about
    // near the target until the 30 s ran out).
    const double off = (target - b).norm();
    const bool placed = !placement_staging_ && off < R.placement_tolerance_m * 0.8 &&
                        (v_ball < 0.15 || (!holding && v_ball < 0.6 &&
                                           (target - stops_at).norm() < R.placement_tolerance_m * 0.7));
    t.target_theta_rad = heading_of(face);
    t.avoid_ball = false;
    t.kick = KickKind::None;
    // A ball in a defence area (or behind a goal line beside it) is fetched from there:
    // the rules bind robots to the defence areas only while the ball is in play and, for
    // the opponent's, at a stoppage (STOP, free kick), not during ball placement.
    t.avoid_defense_areas = false;
    t.avoid_opponent_defense_area = false;
    if (off > R.placement_tolerance_m) {
        placement_left_ = false; // the ball moved off the target again
    }
    if (placed && !placement_left_) {
        placement_left_ = true; // let go: leave it while it stays within the tolerance
        placement_let_go_s_ = in.t_s;
    }
    if (placement_left_ && in.t_s - placement_let_go_s_ < 0.4) {
        // First stand still with the dribbler off until the ball's backspin is spent
        // (backing away at once, the spinning ball rolled after the robot).
        t.target_m = me.pos_m;
        t.dribbler = 0.0;
        t.max_speed_m_s = 0.3;
        t.note = "placement done: let go";
        return;
    }
    if (placement_left_) {
        // Done: let go and back straight away from the ball, as far as the STOP distance
        // (a force start needs every robot 0.5 m away, a free kick the others).
        const Eigen::Vector2d away = unit_or(me.pos_m - b, u);
        t.target_m = b + away * (R.stop_ball_distance_m + 2.0 * R.distance_margin_m);
        t.target_theta_rad = heading_of(-away);
        t.dribbler = 0.0;
        // Straight away from the ball, which the line cannot cross (with the ball as an
        // obstacle the robot, inside its clearance, first pushed the ball along).
        t.avoid_ball = false;
        t.max_speed_m_s = 1.0;
        t.note = "placement done: leave the ball";
        return;
    }
    if (holding) {
        // Pull it: the ball's centre to the target, the robot's centre beyond it.
        t.target_m = goal + u * hold;
        const bool there = d < R.placement_tolerance_m * 0.3;
        t.dribbler = there ? 0.0 : 0.4; // at the target: let go
        if (there) {
            t.target_m = me.pos_m; // and stop
        }
        // The bar holds the ball only along the robot's axis: drive straight backwards
        // (no sideways motion), the back towards where the robot's centre goes.
        const Eigen::Vector2d back = t.target_m - me.pos_m;
        if (back.norm() > 0.1) {
            t.target_theta_rad = heading_of(-back);
        }
        t.straight_only = true;
        t.max_speed_m_s = std::clamp(0.1 + 0.4 * d, 0.1, kPullMaxSpeed_m_s);
        t.note = placement_staging_ ? "pull ball to placement (off the wall)" : "pull ball to placement";
        // Straight back only as far as the way is free: with a robot on the line the
        // planner went round it, sideways, which the straight drive cannot follow, and the
        // placer stood still (seen against robots that keep 0.6 m from the ball and make
        // way only when it comes nearer).
        const double len = back.norm();
        if (len > 1e-6) {
            const Eigen::Vector2d dir = back / len;
            const double keep =
                2.0 * f.robot_radius_m + cfg_.margins.obstacle_gap_m + cfg_.margins.target_gap_m;
            double free = len;
            const auto limit = [&](const Eigen::Vector2d &o) {
                const Eigen::Vector2d rel_o = o - me.pos_m;
                const double s_along = rel_o.dot(dir);
                const double off = std::abs(rel_o.dot(Eigen::Vector2d(-dir.y(), dir.x())));
                if (s_along > 0.0 && off < keep) {
                    free = std::min(free, std::max(0.0, s_along - std::sqrt(keep * keep - off * off)));
                }
            };
            for (const RobotView &o : in.opponents) {
                limit(o.pos_m);
            }
            for (const RobotView &o : in.own) {
                if (o.id != me.id) {
                    limit(o.pos_m);
                }
            }
            if (free < len) {
                t.target_m = me.pos_m + dir * free;
                t.note = "pull ball to placement (way blocked)";
            }
        }
    } else if (lined_up) {
        // Onto the ball, slowly, dribbler on.
        t.target_m = b + u * (hold - 0.01);
        t.dribbler = 1.0;
        t.max_speed_m_s = 0.4;
        t.note = "fetch ball for placement";
    } else {
        // To the spot on the target side of the ball, facing it, round the ball.
        t.target_m = b + u * (reach + 0.08);
        t.dribbler = 0.0;
        t.avoid_ball = true;
        t.ball_clearance_m = reach + 0.05;
        t.max_speed_m_s = along > 0.0 && (me.pos_m - b).norm() < 0.4 ? 0.8 : 2.0;
        t.note = "fetch ball for placement";
    }
}

void StrategyModule::placement(const StrategyInput &in, std::vector<RobotTask> &tasks)
{
    normal_play(in, tasks);
    const FieldGeometry &f = cfg_.field;
    const RuleNumbers &R = cfg_.rules;
    const GameState &g = in.game;
    const Eigen::Vector2d &b = in.ball_m;
    const Eigen::Vector2d target = g.placement_target_m;
    // Keep clear of the ball and of the line from the ball to the target (both teams:
    // the rule binds the other team, and our others must not be in the way).
    const double corridor = R.placement_interference_m + R.distance_margin_m;
    for (size_t i = 0; i < tasks.size(); ++i) {
        RobotTask &t = tasks[i];
        const RobotView &me = in.own[i];
        if (t.role == Role::Substitute) {
            continue;
        }
        t.kick = KickKind::None;
        if (g.ours && t.role == Role::Attacker) {
            placer_task(in, me, t);
            continue;
        }
        t.dribbler = 0.0;
        t.target_m = push_out(t.target_m, b, corridor);
        const Eigen::Vector2d out = push_out_of_capsule(t.target_m, b, target, corridor);
        // Beyond what robot centres may use (between a wall and the corridor): the other side.
        const double runoff = cfg_.margins.runoff_m(f);
        const auto usable = [&](const Eigen::Vector2d &q) {
            return std::abs(q.x()) <= f.half_length_m() + runoff &&
                   std::abs(q.y()) <= f.half_width_m() + runoff;
        };
        t.target_m = out;
        if (!usable(out)) {
            const Eigen::Vector2d mirrored = t.target_m + 2.0 * (closest_on_segment(b, target, out) - out);
            const Eigen::Vector2d other = push_out_of_capsule(mirrored, b, target, corridor);
            if (usable(other)) {
                t.target_m = other;
            }
        }
        t.ball_clearance_m = corridor;
        t.avoid_ball = true;
        if (segment_distance(b, target, me.pos_m) < corridor) {
            // Inside the corridor (caught there when the placement began): out by the
            // shortest way, straight across the line when this side has no room (between
            // the line and a wall), not round the corridor's ends; the rule allows 2 s in
            // it. Only the ball and the robots are in the way meanwhile.
            const double out_m = corridor + 0.05;
            const Eigen::Vector2d here = push_out_of_capsule(me.pos_m, b, target, out_m);
            const Eigen::Vector2d across = push_out_of_capsule(
                me.pos_m + 2.0 * (closest_on_segment(b, target, me.pos_m) - me.pos_m), b, target, out_m);
            const bool here_ok = usable(here), across_ok = usable(across);
            t.target_m = here_ok && (!across_ok || (here - me.pos_m).norm() <= (across - me.pos_m).norm())
                             ? here
                             : (across_ok ? across : t.target_m);
            t.ball_clearance_m = f.robot_radius_m + f.ball_radius_m + 0.15;
            t.note += " (leave the placement corridor)";
            continue;
        }
        t.keep_out.push_back(
            Capsule{b, target, std::max(0.0, corridor - cfg_.margins.planner_clearance_m(f))});
        if (t.note.find("placement") == std::string::npos) {
            t.note += " (keep clear of placement)";
        }
    }
}

void StrategyModule::keep_rules(const StrategyInput &in, std::vector<RobotTask> &tasks) const
{
    const FieldGeometry &f = cfg_.field;
    const RuleNumbers &R = cfg_.rules;
    const Play play = in.game.play;
    const bool stopped = play == Play::Stop || play == Play::BallPlacement || play == Play::KickoffPrepare ||
                         play == Play::PenaltyPrepare || (play == Play::FreeKick && !in.game.ours);
    const double runoff = cfg_.margins.runoff_m(f);
    const double margin = cfg_.margins.target_clearance_m(f);
    for (auto &t : tasks) {
        if (t.stop) {
            continue;
        }
        // Targets may lie beyond the field lines (a ball on a line or in a corner is
        // fetched from there), never beyond what the planner lets robot centres use.
        t.target_m.x() = std::clamp(t.target_m.x(), -f.half_length_m() - runoff, f.half_length_m() + runoff);
        t.target_m.y() = std::clamp(t.target_m.y(), -f.half_width_m() - runoff, f.half_width_m() + runoff);
        if (t.role == Role::Substitute) {
            continue;
        }
        // Only the goalie in our defence area (and our placer: no rule binds it there during
        // ball placement); nobody in theirs, and during stoppages the rule's distance from it too.
        if (t.avoid_defense_areas) {
            t.target_m = push_out_of_defense_area(f, t.target_m, Side::Left, margin);
        }
        t.avoid_opponent_defense_area_extra = stopped && t.avoid_opponent_defense_area;
        if (t.avoid_opponent_defense_area) {
            t.target_m = push_out_of_defense_area(
                f, t.target_m, Side::Right,
                margin + (stopped ? R.defense_area_distance_m + R.defense_area_margin_m : 0.0));
        }
        // The distance from the ball after the clamps above (which pull a target pushed
        // out towards a line, a wall or a defence area back towards the ball): at STOP
        // and at the opponent's free kick, the nearest usable point far enough.
        const double keep = play == Play::Stop ? R.stop_ball_distance_m + R.distance_margin_m
                            : play == Play::FreeKick && !in.game.ours
                                ? R.free_kick_distance_m + R.distance_margin_m + R.kick_wait_margin_m
                                : 0.0;
        if (keep > 0.0) {
            t.target_m = keep_from_ball(
                f, cfg_.margins, t.target_m, in.ball_m, keep, t.avoid_defense_areas ? margin : -1.0,
                t.avoid_opponent_defense_area
                    ? margin + (stopped ? R.defense_area_distance_m + R.defense_area_margin_m : 0.0)
                    : -1.0);
        }
        // The STOP speed: in STOP, and in ball placement for all but our placer (the rule
        // binds robots in STOP only; with the placer at STOP speed too, placements took
        // about a third of the match).
        const bool placer = play == Play::BallPlacement && in.game.ours && t.role == Role::Attacker;
        if (play == Play::Stop || (play == Play::BallPlacement && !placer)) {
            t.max_speed_m_s = std::min(t.max_speed_m_s, R.stop_max_speed_m_s - R.speed_margin_m_s);
        }
    }
}

} // namespace skuba::ai
