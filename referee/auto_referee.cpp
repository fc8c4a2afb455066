#include "referee/auto_referee.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "common/constants.hpp"
#include "referee/events.hpp"
#include "referee/geometry.hpp"

namespace skuba::referee {

namespace {

using R = referee_t;
using E = game_event_t;

constexpr int kSlots = 2 * kRobotsPerTeam;
int slot(Team t, int id) { return team_index(t) * kRobotsPerTeam + id; }

bool is_free_kick(std::int8_t c)
{
    return c == R::COMMAND_DIRECT_FREE_YELLOW || c == R::COMMAND_DIRECT_FREE_BLUE ||
           c == R::COMMAND_INDIRECT_FREE_YELLOW || c == R::COMMAND_INDIRECT_FREE_BLUE;
}

enum class Phase { Halted, Stop, Placement, Prepare, Restart, Running };

Phase phase_of(const GameView &g)
{
    if (g.stage == R::STAGE_POST_GAME || g.stage == R::STAGE_NORMAL_HALF_TIME ||
        g.stage == R::STAGE_EXTRA_TIME_BREAK || g.stage == R::STAGE_EXTRA_HALF_TIME ||
        g.stage == R::STAGE_PENALTY_SHOOTOUT_BREAK) {
        return Phase::Halted;
    }
    if (g.ball_in_play) {
        return Phase::Running;
    }
    switch (g.command) {
    case R::COMMAND_STOP:
        return Phase::Stop;
    case R::COMMAND_BALL_PLACEMENT_BLUE:
    case R::COMMAND_BALL_PLACEMENT_YELLOW:
        return Phase::Placement;
    case R::COMMAND_PREPARE_KICKOFF_BLUE:
    case R::COMMAND_PREPARE_KICKOFF_YELLOW:
    case R::COMMAND_PREPARE_PENALTY_BLUE:
    case R::COMMAND_PREPARE_PENALTY_YELLOW:
        return Phase::Prepare;
    case R::COMMAND_NORMAL_START:
        return Phase::Restart;
    default:
        return is_free_kick(g.command) ? Phase::Restart : Phase::Halted;
    }
}

struct Contact {
    bool now = false;
    bool kicked = false; // this contact already counted as a kick
    bool dribble_called = false;
    Eigen::Vector2d dribble_start{0.0, 0.0};
    double speed_at_start = 0.0;
};

struct PushTrack {
    bool active = false;
    Eigen::Vector2d a0{0.0, 0.0}, b0{0.0, 0.0};
    bool called = false;
};

} // namespace

struct AutoReferee::Impl {
    Rules r;
    FieldGeometry f;

    std::optional<WorldSnapshot> prev;
    std::optional<Touch> last_touch;
    std::vector<Kick> kicks;
    std::array<Contact, kSlots> contact{};

    // since each team's last touch
    std::array<double, 2> max_height_since{0.0, 0.0};
    std::array<std::optional<Touch>, 2> team_last_touch;
    bool crossed_midline = false;                      // since the last touch, from the toucher's own half
    bool midline_from_own_half = false;                // the last touch was in the toucher's own half
    Team kick_team = Team::Blue;                       // the team of the last touch
    std::optional<std::int64_t> kick_speed_called_for; // the touch time already called for speed

    // double touch after a restart
    bool dt_armed = false;
    bool dt_separated = false;
    Touch dt_kicker;
    Eigen::Vector2d dt_ball_at_play{0.0, 0.0};
    std::int64_t dt_in_play_since = -1;

    // per command (STOP / placement / restart)
    std::int64_t command_since = -1;
    std::array<bool, kSlots> stop_speed_called{};
    std::array<bool, kSlots> stop_close_called{};
    std::array<bool, kSlots> kick_point_called{};
    std::array<bool, kSlots> defense_close_called{};
    std::array<bool, kSlots> interference_called{};
    std::array<std::int64_t, kSlots> interference_since{};
    bool out_called = false;

    // non-stopping fouls: once per robot per foul_repeat_us
    std::map<std::pair<int, int>, std::int64_t> last_call;

    // robot pairs (blue i, yellow j)
    std::array<std::array<bool, kRobotsPerTeam>, kRobotsPerTeam> pair_contact{};
    std::array<std::array<std::int64_t, kRobotsPerTeam>, kRobotsPerTeam> pair_called{};
    std::array<std::array<PushTrack, kRobotsPerTeam>, kRobotsPerTeam> push{};

    Impl(const Rules &rules, const FieldGeometry &field) : r(rules), f(field)
    {
        for (auto &row : pair_called) {
            row.fill(std::numeric_limits<std::int64_t>::min() / 2);
        }
    }

    double touch_distance() const { return f.robot_radius_m + f.ball_radius_m + r.touch_margin_m; }

    bool may_call(int type, int s, std::int64_t t)
    {
        auto it = last_call.find({type, s});
        if (it != last_call.end() && t - it->second < r.foul_repeat_us) {
            return false;
        }
        last_call[{type, s}] = t;
        return true;
    }

    void new_command(const GameView &g)
    {
        command_since = g.command_since_us;
        stop_speed_called.fill(false);
        stop_close_called.fill(false);
        kick_point_called.fill(false);
        defense_close_called.fill(false);
        interference_called.fill(false);
        interference_since.fill(-1);
        out_called = false;
        if (!g.ball_in_play) {
            dt_armed = false;
        }
    }

    std::vector<game_event_t> step(const WorldSnapshot &w, const GameView &g);
    void record_kick(const RobotState &rb, const BallState &b, const GameView &g)
    {
        Kick k;
        k.team = rb.team;
        k.id = rb.id;
        k.t_us = prev ? prev->t_us : 0;
        const Side opp = opposite(side_of(rb.team, g.blue_on_positive_half));
        const Eigen::Vector2d bp = b.position.head<2>();
        const Eigen::Vector2d v = b.velocity.head<2>();
        const double gx = opp == Side::Left ? -f.half_length_m() : f.half_length_m();
        if (v.norm() >= r.shot_min_speed_m_s && std::abs(v.x()) > 1e-6 && (gx - bp.x()) * v.x() > 0.0) {
            const double y_at = bp.y() + v.y() * (gx - bp.x()) / v.x();
            k.towards_goal = std::abs(y_at) <= 0.5 * f.goal_width_m;
        }
        kicks.push_back(k);
    }
    void touches(const WorldSnapshot &w, const GameView &g, Phase ph, std::vector<game_event_t> &ev);
    void ball_leaving(const WorldSnapshot &w, const GameView &g, std::vector<game_event_t> &ev);
    void stop_rules(const WorldSnapshot &w, const GameView &g, Phase ph, std::vector<game_event_t> &ev);
    void robot_pairs(const WorldSnapshot &w, const GameView &g, std::vector<game_event_t> &ev);
};

void AutoReferee::Impl::touches(const WorldSnapshot &w, const GameView &g, Phase ph,
                                std::vector<game_event_t> &ev)
{
    const BallState &b = *w.ball;
    const Eigen::Vector2d bp = b.position.head<2>();
    const double speed = b.velocity.norm();
    const double prev_speed = prev && prev->ball ? prev->ball->velocity.norm() : speed;
    const bool on_ground_reach = b.position.z() <= f.robot_height_m + f.ball_radius_m;
    const bool active = ph == Phase::Running || ph == Phase::Restart;

    std::array<bool, kSlots> now{};
    std::vector<const RobotState *> touching;
    for (const auto &rb : w.robots) {
        if (on_ground_reach && (rb.position - bp).norm() <= touch_distance()) {
            now[slot(rb.team, rb.id)] = true;
            touching.push_back(&rb);
        }
    }
    for (int s = 0; s < kSlots; ++s) {
        Contact &c = contact[s];
        if (c.now && !now[s] && !c.kicked && speed - c.speed_at_start >= r.kick_speed_gain_m_s) {
            // The contact ended with the ball faster: a kick by this robot.
            for (const auto &rb : w.robots) {
                if (slot(rb.team, rb.id) == s) {
                    record_kick(rb, b, g);
                }
            }
        }
        if (now[s] && !c.now) {
            c = Contact{};
            c.dribble_start = bp;
            c.speed_at_start = prev_speed;
        }
        c.now = now[s];
    }

    for (const RobotState *rb : touching) {
        const int s = slot(rb->team, rb->id);
        Contact &c = contact[s];
        const Side own = side_of(rb->team, g.blue_on_positive_half);
        const Side opp = opposite(own);
        const Team t = rb->team;

        // Double touch (rule book "Double Touch"): the kicker touches again before another
        // robot did, or stays in contact while the ball moves on past the in-play distance.
        if (dt_armed && active && ph == Phase::Running) {
            if (t == dt_kicker.team && rb->id == dt_kicker.id) {
                const bool again = dt_separated;
                const bool carried = (bp - dt_ball_at_play).norm() > r.in_play_distance_m;
                if (again || carried) {
                    game_event_t e = make_event(E::TYPE_ATTACKER_DOUBLE_TOUCHED_BALL, w.t_us, t, rb->id);
                    set_location(e, dt_ball_at_play);
                    e.description = "Double Touch: the kicker touches the ball again before another robot";
                    ev.push_back(e);
                    dt_armed = false;
                }
            } else {
                dt_armed = false;
            }
        }

        if (active) {
            // Attacker touching the ball inside the opponent's defence area (partially inside).
            const double opp_inside = defense_area_depth_inside(rb->position, opp, f) + f.robot_radius_m;
            if (opp_inside > 0.0 && may_call(E::TYPE_ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA, s, w.t_us)) {
                game_event_t e = make_event(E::TYPE_ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA, w.t_us, t, rb->id);
                set_location(e, rb->position);
                e.distance = static_cast<float>(opp_inside);
                e.description = "Attacker In Defense Area: no touching the ball partially or fully inside "
                                "the opponent defence area";
                ev.push_back(e);
            }
            // A defender other than the keeper touching the ball wholly inside its own area.
            const double own_inside = defense_area_depth_inside(rb->position, own, f);
            if (rb->id != g.goalie[team_index(t)] && own_inside >= f.robot_radius_m &&
                may_call(E::TYPE_DEFENDER_IN_DEFENSE_AREA, s, w.t_us)) {
                game_event_t e = make_event(E::TYPE_DEFENDER_IN_DEFENSE_AREA, w.t_us, t, rb->id);
                set_location(e, rb->position);
                e.distance = static_cast<float>(own_inside);
                e.description = "Defender In Defense Area: only the keeper touches the ball inside its "
                                "defence area (penalty kick)";
                ev.push_back(e);
            }
            // Dribbling: at most 1 m from where the contact began.
            if (!c.dribble_called && (bp - c.dribble_start).norm() > r.max_dribbling_m) {
                c.dribble_called = true;
                game_event_t e = make_event(E::TYPE_BOT_DRIBBLED_BALL_TOO_FAR, w.t_us, t, rb->id);
                set_location(e, c.dribble_start);
                set_kick_location(e, c.dribble_start);
                set_end_location(e, bp);
                e.distance = static_cast<float>((bp - c.dribble_start).norm());
                e.description = "Dribbling: at most 1 m from where the dribbling began";
                ev.push_back(e);
            }
        }

        // A kick: the touch sped the ball up.
        if (!c.kicked && speed - c.speed_at_start >= r.kick_speed_gain_m_s) {
            c.kicked = true;
            record_kick(*rb, b, g);
        }

        team_last_touch[team_index(t)] = Touch{t, rb->id, w.t_us, bp};
        max_height_since[team_index(t)] = 0.0;
    }
    // The last touch: of several robots at once, the nearest.
    if (!touching.empty()) {
        const RobotState *nearest =
            *std::min_element(touching.begin(), touching.end(), [&](auto *x, auto *y) {
                return (x->position - bp).norm() < (y->position - bp).norm();
            });
        last_touch = Touch{nearest->team, nearest->id, w.t_us, bp};
        const Side own = side_of(nearest->team, g.blue_on_positive_half);
        const double own_x = own == Side::Left ? -bp.x() : bp.x();
        crossed_midline = false;
        midline_from_own_half = own_x > f.ball_radius_m;
        kick_team = nearest->team;
    }

    // The kicker separated from the ball (double touch needs a new contact).
    if (dt_armed && !contact[slot(dt_kicker.team, dt_kicker.id)].now) {
        dt_separated = true;
    }

    // Ball speed (rule book "Ball Speed"): 6.5 m/s in 3D, charged to the last toucher.
    if (active && last_touch && speed > r.max_ball_speed_m_s && kick_speed_called_for != last_touch->t_us &&
        w.t_us - last_touch->t_us <= 200'000) {
        kick_speed_called_for = last_touch->t_us;
        game_event_t e =
            make_event(E::TYPE_BOT_KICKED_BALL_TOO_FAST, w.t_us, last_touch->team, last_touch->id);
        set_location(e, bp);
        e.speed = static_cast<float>(speed);
        e.chipped = b.position.z() > f.ball_radius_m + 0.01 || b.velocity.z() > 0.1;
        e.description = "Ball Speed: at most 6.5 m/s in 3D";
        ev.push_back(e);
    }
}

void AutoReferee::Impl::ball_leaving(const WorldSnapshot &w, const GameView &g, std::vector<game_event_t> &ev)
{
    const BallState &b = *w.ball;
    const double rb = f.ball_radius_m;
    const double hl = f.half_length_m();
    const double hw = f.half_width_m();
    const Eigen::Vector3d p = b.position;
    const Eigen::Vector3d q = prev && prev->ball ? prev->ball->position : p;

    // Goal line: the whole ball beyond the line.
    if (std::abs(p.x()) > hl + rb) {
        const double s = p.x() > 0.0 ? 1.0 : -1.0;
        const double xs = s * q.x();
        const double frac =
            s * p.x() > xs + 1e-12 ? std::clamp((hl + rb - xs) / (s * p.x() - xs), 0.0, 1.0) : 1.0;
        const Eigen::Vector3d c = q + frac * (p - q); // where the ball crossed
        const Side line = s > 0.0 ? Side::Right : Side::Left;
        const Team defender =
            side_of(Team::Blue, g.blue_on_positive_half) == line ? Team::Blue : Team::Yellow;
        const Team attacker = other_team(defender);
        const bool between_posts = std::abs(c.y()) <= 0.5 * f.goal_width_m - rb;
        const bool below_bar = c.z() + rb <= f.goal_height_m;
        if (between_posts && below_bar) {
            game_event_t e =
                make_event(E::TYPE_POSSIBLE_GOAL, w.t_us, attacker, last_touch ? last_touch->id : -1);
            set_location(e, c.head<2>());
            if (last_touch) {
                e.kicking_team = static_cast<int8_t>(team_index(last_touch->team));
                set_kick_location(e, last_touch->ball_position);
            }
            const auto &scorer = team_last_touch[team_index(attacker)];
            e.max_ball_height = scorer ? static_cast<float>(max_height_since[team_index(attacker)]) : 0.0f;
            if (scorer) {
                e.last_touch_by_team_us = scorer->t_us;
            }
            int n = 0;
            for (const auto &r0 : w.robots) {
                if (r0.team == attacker && robot_on_field(r0.position, f)) {
                    ++n;
                }
            }
            e.num_robots_on_field = static_cast<int16_t>(n);
            e.num_robots_allowed = static_cast<int16_t>(g.max_allowed_bots[team_index(attacker)]);
            e.description =
                "Scoring Goals: the whole ball crossed the goal line between the posts below the goal height";
            ev.push_back(e);
            out_called = true;
            return;
        }
        // Aimless kick (Division B): from the toucher's own half over the midline and the
        // opponent's goal line, touching nobody else.
        const bool aimless = last_touch && last_touch->team == attacker && crossed_midline;
        game_event_t e = make_event(aimless ? E::TYPE_AIMLESS_KICK : E::TYPE_BALL_LEFT_FIELD_GOAL_LINE,
                                    w.t_us, last_touch ? std::optional<Team>(last_touch->team) : std::nullopt,
                                    last_touch ? last_touch->id : -1);
        set_location(e, c.head<2>());
        if (aimless) {
            set_kick_location(e, last_touch->ball_position);
            e.description = "Aimless Kick: over the midline and the opponent goal line, touching nobody";
        } else {
            e.description = "Goal Line Crossing: the whole ball over the goal line outside the goal";
        }
        ev.push_back(e);
        out_called = true;
        return;
    }
    if (std::abs(p.y()) > hw + rb) {
        const double s = p.y() > 0.0 ? 1.0 : -1.0;
        const double ys = s * q.y();
        const double frac =
            s * p.y() > ys + 1e-12 ? std::clamp((hw + rb - ys) / (s * p.y() - ys), 0.0, 1.0) : 1.0;
        const Eigen::Vector3d c = q + frac * (p - q);
        game_event_t e = make_event(E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE, w.t_us,
                                    last_touch ? std::optional<Team>(last_touch->team) : std::nullopt,
                                    last_touch ? last_touch->id : -1);
        set_location(e, c.head<2>());
        e.description = "Touch Line Crossing: the whole ball over a touch line";
        ev.push_back(e);
        out_called = true;
    }
}

void AutoReferee::Impl::stop_rules(const WorldSnapshot &w, const GameView &g, Phase ph,
                                   std::vector<game_event_t> &ev)
{
    const Eigen::Vector2d bp = w.ball ? Eigen::Vector2d(w.ball->position.head<2>()) : Eigen::Vector2d(0, 0);
    const bool grace_over = w.t_us - g.command_since_us >= r.grace_us;
    for (const auto &rb : w.robots) {
        const int s = slot(rb.team, rb.id);
        const Side opp = opposite(side_of(rb.team, g.blue_on_positive_half));
        if (ph == Phase::Stop && grace_over) {
            const double v = rb.velocity.norm();
            if (v > r.stop_max_speed_m_s && !stop_speed_called[s]) {
                stop_speed_called[s] = true;
                game_event_t e = make_event(E::TYPE_BOT_TOO_FAST_IN_STOP, w.t_us, rb.team, rb.id);
                set_location(e, rb.position);
                e.speed = static_cast<float>(v);
                e.description = "Robot Stop Speed: at most 1.5 m/s in stop (2 s grace)";
                ev.push_back(e);
            }
            const double d = (rb.position - bp).norm();
            if (w.ball && d < r.stop_ball_distance_m && !stop_close_called[s]) {
                stop_close_called[s] = true;
                game_event_t e = make_event(E::TYPE_DEFENDER_TOO_CLOSE_TO_KICK_POINT, w.t_us, rb.team, rb.id);
                set_location(e, rb.position);
                e.distance = static_cast<float>(d);
                e.message = std::string(kNoSanction) + "closer than 0.5 m to the ball in stop";
                e.description = "Stop: robots keep 0.5 m from the ball (no automatic sanction)";
                ev.push_back(e);
            }
        }
        if ((ph == Phase::Stop || (ph == Phase::Restart && is_free_kick(g.command))) && grace_over &&
            !defense_close_called[s]) {
            const double d = f.distance_to_defense_area(rb.position, opp) - f.robot_radius_m;
            if (d < r.defense_area_distance_m) {
                defense_close_called[s] = true;
                game_event_t e =
                    make_event(E::TYPE_ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA, w.t_us, rb.team, rb.id);
                set_location(e, rb.position);
                e.distance = static_cast<float>(d);
                if (w.ball) {
                    set_end_location(e, bp);
                }
                e.description =
                    "Attacker Too Close To Defense Area: 0.2 m in stop and before a free kick (2 s grace)";
                ev.push_back(e);
            }
        }
        if (ph == Phase::Restart && g.restart_team && rb.team != *g.restart_team && w.ball && !g.penalty &&
            !kick_point_called[s]) {
            const double d = (rb.position - bp).norm();
            if (d < r.free_kick_distance_m) {
                kick_point_called[s] = true;
                game_event_t e = make_event(E::TYPE_DEFENDER_TOO_CLOSE_TO_KICK_POINT, w.t_us, rb.team, rb.id);
                set_location(e, rb.position);
                e.distance = static_cast<float>(d);
                e.description = "Defender Too Close To Ball: 0.5 m at the opponent's kick-off or free kick";
                ev.push_back(e);
            }
        }
        if (ph == Phase::Placement && g.placing_team && g.designated_m && rb.team != *g.placing_team &&
            w.ball && !interference_called[s]) {
            const double d = distance_to_segment(rb.position, bp, *g.designated_m);
            if (d < r.placement_interference_distance_m) {
                if (interference_since[s] < 0) {
                    interference_since[s] = w.t_us;
                } else if (w.t_us - interference_since[s] > r.placement_interference_time_us) {
                    interference_called[s] = true;
                    game_event_t e = make_event(E::TYPE_BOT_INTERFERED_PLACEMENT, w.t_us, rb.team, rb.id);
                    set_location(e, rb.position);
                    e.distance = static_cast<float>(d);
                    e.duration = static_cast<float>(us_to_s(w.t_us - interference_since[s]));
                    e.description =
                        "Ball Placement Interference: 0.5 m from the ball-target line, at most 2 s";
                    ev.push_back(e);
                }
            } else {
                interference_since[s] = -1;
            }
        }
    }
}

void AutoReferee::Impl::robot_pairs(const WorldSnapshot &w, const GameView &g, std::vector<game_event_t> &ev)
{
    std::array<const RobotState *, kRobotsPerTeam> blue{}, yellow{};
    for (const auto &rb : w.robots) {
        (rb.team == Team::Blue ? blue : yellow)[rb.id] = &rb;
    }
    std::array<const RobotState *, kSlots> before{};
    if (prev) {
        for (const auto &rb : prev->robots) {
            before[slot(rb.team, rb.id)] = &rb;
        }
    }
    const double contact_d = 2.0 * f.robot_radius_m + r.robot_contact_margin_m;
    for (int i = 0; i < kRobotsPerTeam; ++i) {
        for (int j = 0; j < kRobotsPerTeam; ++j) {
            const RobotState *a = blue[i];
            const RobotState *b = yellow[j];
            if (!a || !b) {
                pair_contact[i][j] = false;
                push[i][j].active = false;
                continue;
            }
            const Eigen::Vector2d ab = b->position - a->position;
            const bool touching = ab.norm() <= contact_d;
            if (touching && !pair_contact[i][j] && w.t_us - pair_called[i][j] >= r.foul_repeat_us) {
                // Crashing: velocities just before the contact, difference projected on the
                // line between the robots.
                const RobotState *pa = before[slot(Team::Blue, i)];
                const RobotState *pb = before[slot(Team::Yellow, j)];
                const Eigen::Vector2d va = pa ? pa->velocity : a->velocity;
                const Eigen::Vector2d vb = pb ? pb->velocity : b->velocity;
                const Eigen::Vector2d n =
                    ab.norm() > 1e-9 ? Eigen::Vector2d(ab.normalized()) : Eigen::Vector2d(1, 0);
                const double crash = (va - vb).dot(n);
                if (crash > r.crash_speed_m_s) {
                    pair_called[i][j] = w.t_us;
                    const double diff = va.norm() - vb.norm();
                    double angle = 0.0;
                    if (va.norm() > 1e-9 && vb.norm() > 1e-9) {
                        angle = std::acos(std::clamp(va.normalized().dot(vb.normalized()), -1.0, 1.0));
                    }
                    const Eigen::Vector2d mid = 0.5 * (a->position + b->position);
                    game_event_t e;
                    if (std::abs(diff) < r.crash_drawn_speed_diff_m_s) {
                        e = make_event(E::TYPE_BOT_CRASH_DRAWN, w.t_us, std::nullopt, i);
                        e.victim_bot = static_cast<int8_t>(j);
                        e.description = "Crashing: both robots at fault (speeds within 0.3 m/s)";
                    } else {
                        const bool blue_faster = diff > 0.0;
                        e = make_event(E::TYPE_BOT_CRASH_UNIQUE, w.t_us,
                                       blue_faster ? Team::Blue : Team::Yellow, blue_faster ? i : j);
                        e.victim_bot = static_cast<int8_t>(blue_faster ? j : i);
                        e.description = "Crashing: the faster robot at fault above 1.5 m/s";
                    }
                    set_location(e, mid);
                    e.speed = static_cast<float>(crash);
                    e.speed_diff = static_cast<float>(std::abs(diff));
                    e.crash_angle = static_cast<float>(angle);
                    ev.push_back(e);
                }
            }
            pair_contact[i][j] = touching;

            // Pushing: both on the ball while both travel towards one of them over 0.2 m.
            PushTrack &pt = push[i][j];
            const bool both_on_ball = contact[slot(Team::Blue, i)].now && contact[slot(Team::Yellow, j)].now;
            if (!both_on_ball) {
                pt.active = false;
                continue;
            }
            if (!pt.active) {
                pt = PushTrack{true, a->position, b->position, false};
                continue;
            }
            if (pt.called) {
                continue;
            }
            const Eigen::Vector2d u0 = pt.b0 - pt.a0;
            if (u0.norm() < 1e-9) {
                continue;
            }
            const Eigen::Vector2d u = u0.normalized();
            const double da = (a->position - pt.a0).dot(u); // > 0: towards yellow
            const double db = (b->position - pt.b0).dot(u);
            std::optional<Team> pusher;
            if (da > r.pushing_distance_m && db > r.pushing_distance_m) {
                pusher = Team::Blue;
            } else if (da < -r.pushing_distance_m && db < -r.pushing_distance_m) {
                pusher = Team::Yellow;
            }
            if (pusher) {
                pt.called = true;
                const bool blue_pushes = *pusher == Team::Blue;
                game_event_t e = make_event(E::TYPE_BOT_PUSHED_BOT, w.t_us, *pusher, blue_pushes ? i : j);
                e.victim_bot = static_cast<int8_t>(blue_pushes ? j : i);
                set_location(e, 0.5 * (a->position + b->position));
                e.distance = static_cast<float>(std::min(std::abs(da), std::abs(db)));
                e.description = "Pushing: both robots on the ball travel towards the opponent over 0.2 m";
                ev.push_back(e);
            }
        }
    }
    (void)g;
}

std::vector<game_event_t> AutoReferee::Impl::step(const WorldSnapshot &w, const GameView &g)
{
    std::vector<game_event_t> ev;
    kicks.clear();
    if (g.command_since_us != command_since) {
        new_command(g);
    }
    const Phase ph = phase_of(g);

    // Arm the double touch rule when a restart enters play.
    if (g.ball_in_play && g.restart_team && g.in_play_since_us != dt_in_play_since) {
        dt_in_play_since = g.in_play_since_us;
        dt_armed = false;
        if (last_touch && last_touch->team == *g.restart_team && last_touch->t_us >= g.command_since_us &&
            w.ball) {
            dt_armed = true;
            dt_separated = !contact[slot(last_touch->team, last_touch->id)].now;
            dt_kicker = *last_touch;
            dt_ball_at_play = w.ball->position.head<2>();
        }
    }
    if (!g.ball_in_play) {
        dt_armed = false;
    }

    if (w.ball) {
        const double h = w.ball->position.z() - f.ball_radius_m;
        for (double &m : max_height_since) {
            m = std::max(m, h);
        }
        if (last_touch) {
            const Side own = side_of(kick_team, g.blue_on_positive_half);
            const double own_x = own == Side::Left ? -w.ball->position.x() : w.ball->position.x();
            if (midline_from_own_half && own_x < -f.ball_radius_m) {
                crossed_midline = true;
            }
        }
        touches(w, g, ph, ev);
        if ((ph == Phase::Running || ph == Phase::Restart) && !out_called) {
            ball_leaving(w, g, ev);
        }
    }
    if (ph != Phase::Halted) {
        stop_rules(w, g, ph, ev);
        robot_pairs(w, g, ev);
    }
    prev = w;
    return ev;
}

AutoReferee::AutoReferee(const Rules &rules, const FieldGeometry &field)
    : impl_(std::make_unique<Impl>(rules, field))
{
}
AutoReferee::~AutoReferee() = default;

std::vector<game_event_t> AutoReferee::step(const WorldSnapshot &world, const GameView &game)
{
    return impl_->step(world, game);
}

const std::optional<Touch> &AutoReferee::last_touch() const { return impl_->last_touch; }
const std::vector<Kick> &AutoReferee::kicks() const { return impl_->kicks; }

} // namespace skuba::referee
