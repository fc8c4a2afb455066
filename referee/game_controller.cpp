#include "referee/game_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/constants.hpp"
#include "referee/events.hpp"
#include "referee/geometry.hpp"

namespace skuba::referee {

namespace {

using R = referee_t;
using E = game_event_t;

// The league numbers team commands in pairs: yellow first, blue = yellow + 1.
std::int8_t team_command(std::int8_t yellow_variant, Team t)
{
    return static_cast<std::int8_t>(yellow_variant + (t == Team::Blue ? 1 : 0));
}

std::optional<Team> command_team(std::int8_t c)
{
    switch (c) {
    case R::COMMAND_PREPARE_KICKOFF_YELLOW:
    case R::COMMAND_PREPARE_PENALTY_YELLOW:
    case R::COMMAND_DIRECT_FREE_YELLOW:
    case R::COMMAND_INDIRECT_FREE_YELLOW:
    case R::COMMAND_TIMEOUT_YELLOW:
    case R::COMMAND_BALL_PLACEMENT_YELLOW:
        return Team::Yellow;
    case R::COMMAND_PREPARE_KICKOFF_BLUE:
    case R::COMMAND_PREPARE_PENALTY_BLUE:
    case R::COMMAND_DIRECT_FREE_BLUE:
    case R::COMMAND_INDIRECT_FREE_BLUE:
    case R::COMMAND_TIMEOUT_BLUE:
    case R::COMMAND_BALL_PLACEMENT_BLUE:
        return Team::Blue;
    default:
        return std::nullopt;
    }
}

bool is_kickoff_prep(std::int8_t c)
{
    return c == R::COMMAND_PREPARE_KICKOFF_YELLOW || c == R::COMMAND_PREPARE_KICKOFF_BLUE;
}
bool is_penalty_prep(std::int8_t c)
{
    return c == R::COMMAND_PREPARE_PENALTY_YELLOW || c == R::COMMAND_PREPARE_PENALTY_BLUE;
}
bool is_free_kick(std::int8_t c)
{
    return c == R::COMMAND_DIRECT_FREE_YELLOW || c == R::COMMAND_DIRECT_FREE_BLUE ||
           c == R::COMMAND_INDIRECT_FREE_YELLOW || c == R::COMMAND_INDIRECT_FREE_BLUE;
}
bool is_placement(std::int8_t c)
{
    return c == R::COMMAND_BALL_PLACEMENT_YELLOW || c == R::COMMAND_BALL_PLACEMENT_BLUE;
}
bool is_timeout(std::int8_t c) { return c == R::COMMAND_TIMEOUT_YELLOW || c == R::COMMAND_TIMEOUT_BLUE; }

bool is_half(std::int8_t s)
{
    return s == R::STAGE_NORMAL_FIRST_HALF || s == R::STAGE_NORMAL_SECOND_HALF ||
           s == R::STAGE_EXTRA_FIRST_HALF || s == R::STAGE_EXTRA_SECOND_HALF;
}
bool is_break(std::int8_t s)
{
    return s == R::STAGE_NORMAL_HALF_TIME || s == R::STAGE_EXTRA_TIME_BREAK ||
           s == R::STAGE_EXTRA_HALF_TIME || s == R::STAGE_PENALTY_SHOOTOUT_BREAK;
}
bool is_pre(std::int8_t s)
{
    return s == R::STAGE_NORMAL_FIRST_HALF_PRE || s == R::STAGE_NORMAL_SECOND_HALF_PRE ||
           s == R::STAGE_EXTRA_FIRST_HALF_PRE || s == R::STAGE_EXTRA_SECOND_HALF_PRE;
}

struct TeamState {
    int score = 0;
    int red_cards = 0;
    int yellow_cards = 0;
    std::vector<std::int64_t> card_left_us;
    int timeouts = 0;
    std::int64_t timeout_left_us = 0;
    int goalie = 0;
    int fouls = 0;
    int placement_failures = 0;
    bool placement_failures_reached = false;
    bool can_place = true;
    std::int64_t last_non_stopping_foul_us = std::numeric_limits<std::int64_t>::min() / 2;
    std::int64_t too_many_since_us = -1;
    int shootout_kicks = 0;
    int shootout_goals = 0;
};

} // namespace

struct GameController::Impl {
    RefereeConfig cfg;
    const Rules &r = cfg.rules;
    const FieldGeometry &f = cfg.field;

    std::int8_t stage = R::STAGE_NORMAL_FIRST_HALF_PRE;
    std::int64_t stage_left_us = 0;
    std::int8_t command = R::COMMAND_HALT;
    std::int32_t counter = 0;
    std::int64_t command_t_us = 0;
    std::optional<std::int8_t> next;
    std::optional<Eigen::Vector2d> designated;
    bool blue_pos = false;
    std::array<TeamState, 2> teams;
    std::optional<std::int64_t> last_t_us;
    std::int64_t now_us = 0;

    // restart in progress
    std::optional<Team> restart_team; // kick-off / penalty / free kick team
    bool penalty_restart = false;     // the current NORMAL_START is a penalty
    bool in_play = false;
    std::int64_t in_play_since_us = 0;
    std::optional<Eigen::Vector2d> ball_ref;  // where the ball lay when the restart was issued
    std::optional<Eigen::Vector2d> last_ball; // the ball in the latest snapshot
    std::int64_t action_deadline_us = 0;
    bool action_timed = false;

    // ball placement
    std::optional<Team> placing;
    std::int64_t placement_start_us = 0;
    Eigen::Vector2d placement_ball_start{0.0, 0.0};
    int placement_round = 0;                  // 0: the first team asked, 1: the other team
    std::optional<std::int8_t> original_next; // the restart before a failed placement passed it on
    bool ball_placed = false;                 // this stoppage's ball is placed (by a team or the controller)
    std::int64_t ball_missing_since_us = -1;

    // running play watches (controller-raised events)
    Eigen::Vector2d progress_anchor{0.0, 0.0};
    std::int64_t progress_since_us = 0;
    std::array<std::int64_t, 2> in_defense_since_us{-1, -1};

    Team half_kickoff = Team::Blue; // the team kicking off the current (or coming) half
    Team force_start_placer = Team::Blue;
    int halves_played = 0;
    std::int64_t running_us = 0;
    std::optional<Team> timeout_team;
    std::int8_t command_before_timeout = R::COMMAND_STOP;
    std::vector<game_event_t> game_events; // since the game last continued
    std::string status;

    // shoot-out
    Team shootout_next = Team::Blue;
    bool shootout_attempt = false;

    explicit Impl(const RefereeConfig &c) : cfg(c)
    {
        blue_pos = cfg.blue_on_positive_half;
        half_kickoff = cfg.first_kickoff;
        force_start_placer = cfg.first_kickoff;
        for (int i = 0; i < 2; ++i) {
            teams[i].timeouts = r.timeouts;
            teams[i].timeout_left_us = r.timeout_time_us;
            teams[i].goalie = cfg.goalie[i];
            teams[i].can_place = cfg.can_place_ball[i];
        }
    }

    TeamState &team(Team t) { return teams[team_index(t)]; }
    const TeamState &team(Team t) const { return teams[team_index(t)]; }
    Side side(Team t) const { return side_of(t, blue_pos); }

    int max_allowed(Team t) const
    {
        const TeamState &s = team(t);
        return std::max(0, r.max_robots - static_cast<int>(s.card_left_us.size()) - s.red_cards);
    }

    bool can_place(Team t) const
    {
        const TeamState &s = team(t);
        return s.can_place && !s.placement_failures_reached;
    }

    // The game clock runs in running play and during restarts; it stops in HALT, STOP,
    // ball placement and timeouts (rule book "Stopping The Game").
    bool clock_running() const
    {
        if (cfg.clock_runs_in_stoppages) {
            return !is_timeout(command) && command != R::COMMAND_HALT;
        }
        return command != R::COMMAND_HALT && command != R::COMMAND_STOP && !is_placement(command) &&
               !is_timeout(command);
    }

    void raise(game_event_t e, ControllerOutput &out, bool from_controller)
    {
        if (from_controller) {
            e.origin = "game-controller";
        }
        if (e.description.empty()) {
            e.description = std::string(event_type_name(e.type));
        }
        game_events.push_back(e);
        if (game_events.size() > 64) {
            game_events.erase(game_events.begin());
        }
        out.events.push_back(std::move(e));
        out.changed = true;
    }

    void set_command(std::int8_t c, ControllerOutput &out)
    {
        const bool continuing =
            c == R::COMMAND_NORMAL_START || c == R::COMMAND_FORCE_START || is_free_kick(c);
        command = c;
        ++counter;
        command_t_us = now_us;
        out.changed = true;
        action_timed = false;
        if (c != R::COMMAND_NORMAL_START) {
            penalty_restart = false;
        }
        if (continuing) {
            game_events.clear();
            next.reset();
            if (!is_pre(stage) || c != R::COMMAND_NORMAL_START) {
                designated.reset();
            }
        }
        if (c == R::COMMAND_FORCE_START) {
            restart_team.reset();
            start_play();
        } else if (c == R::COMMAND_NORMAL_START || is_free_kick(c)) {
            in_play = false;
            ball_ref = last_ball;
            action_timed = true;
            if (is_free_kick(c)) {
                restart_team = command_team(c);
                action_deadline_us = now_us + r.free_kick_time_us;
            } else {
                action_deadline_us = now_us + (penalty_restart ? r.penalty_time_us : r.kickoff_time_us);
            }
            designated.reset();
        } else {
            in_play = false;
            if (is_kickoff_prep(c) || is_penalty_prep(c)) {
                restart_team = command_team(c);
                penalty_restart = is_penalty_prep(c);
            }
        }
        if (c == R::COMMAND_NORMAL_START && is_pre(stage)) {
            // The PRE stage ends with the kick-off's NORMAL_START.
            stage = static_cast<std::int8_t>(stage + 1);
            stage_left_us = stage == R::STAGE_EXTRA_FIRST_HALF || stage == R::STAGE_EXTRA_SECOND_HALF
                                ? r.extra_half_us
                                : r.half_us;
        }
    }

    void start_play()
    {
        in_play = true;
        in_play_since_us = now_us;
        progress_since_us = now_us;
        in_defense_since_us = {-1, -1};
        for (auto &t : teams) {
            t.too_many_since_us = -1;
        }
    }

    // STOP, then `after` at `where`; the restart team places the ball first if it can.
    void stop_then(std::int8_t after, std::optional<Eigen::Vector2d> where, ControllerOutput &out,
                   const std::string &why)
    {
        next = after;
        designated = where;
        original_next.reset();
        placement_round = 0;
        ball_placed = false;
        drop_placement(out);
        status = why;
        set_command(R::COMMAND_STOP, out); // a new stoppage: a new STOP (its grace starts again)
    }

    void free_kick_for(Team t, const Eigen::Vector2d &at, ControllerOutput &out, const std::string &why)
    {
        stop_then(team_command(R::COMMAND_DIRECT_FREE_YELLOW, t), closest_valid_free_kick_position(at, f, r),
                  out, why);
    }

    void penalty_for(Team t, ControllerOutput &out, const std::string &why)
    {
        stop_then(team_command(R::COMMAND_PREPARE_PENALTY_YELLOW, t), f.penalty_mark(side(other_team(t))),
                  out, why);
    }

    void kickoff_for(Team t, ControllerOutput &out, const std::string &why)
    {
        stop_then(team_command(R::COMMAND_PREPARE_KICKOFF_YELLOW, t), Eigen::Vector2d(0.0, 0.0), out, why);
    }

    void count_foul(Team t, const game_event_t &cause, ControllerOutput &out)
    {
        TeamState &s = team(t);
        ++s.fouls;
        out.changed = true;
        if (s.fouls % r.fouls_per_yellow_card == 0) {
            game_event_t e = make_event(E::TYPE_MULTIPLE_FOULS, now_us, t);
            std::ostringstream m;
            m << s.fouls << " fouls, the last " << event_type_name(cause.type);
            e.message = m.str();
            e.description = "Fouls: every third foul of a team, a yellow card";
            raise(e, out, true);
            yellow_card(t, out);
        }
    }

    void yellow_card(Team t, ControllerOutput &out)
    {
        TeamState &s = team(t);
        ++s.yellow_cards;
        s.card_left_us.push_back(r.yellow_card_us);
        std::sort(s.card_left_us.begin(), s.card_left_us.end());
        out.changed = true;
        if ((s.yellow_cards + s.red_cards) % r.cards_per_penalty == 0) {
            game_event_t e = make_event(E::TYPE_MULTIPLE_CARDS, now_us, t);
            e.description = "Yellow Card: every third card of a team, a penalty kick for the opponent";
            raise(e, out, true);
            penalty_for(other_team(t), out, "third card: penalty kick");
        }
    }

    bool ball_near(const WorldSnapshot &w, const Eigen::Vector2d &p, double tol) const
    {
        return w.ball && (w.ball->position.head<2>() - p).norm() <= tol;
    }

    bool ball_stationary(const WorldSnapshot &w) const
    {
        return w.ball && w.ball->velocity.norm() < r.stationary_speed_m_s;
    }

    int robots_on_field(const WorldSnapshot &w, Team t) const
    {
        int n = 0;
        for (const auto &rb : w.robots) {
            if (rb.team == t && robot_on_field(rb.position, f)) {
                ++n;
            }
        }
        return n;
    }

    bool robots_clear(const WorldSnapshot &w, std::optional<Team> only, double d) const
    {
        if (!w.ball) {
            return false;
        }
        const Eigen::Vector2d b = w.ball->position.head<2>();
        for (const auto &rb : w.robots) {
            if ((!only || rb.team == *only) && (rb.position - b).norm() < d) {
                return false;
            }
        }
        return true;
    }

    bool team_sizes_legal(const WorldSnapshot &w) const
    {
        return robots_on_field(w, Team::Blue) <= max_allowed(Team::Blue) &&
               robots_on_field(w, Team::Yellow) <= max_allowed(Team::Yellow);
    }

    // Kick-off positions (rule book "Kick-Off"): every robot in its own half and outside
    // the centre circle, except one robot of the kicking team anywhere in the circle.
    bool kickoff_positions_legal(const WorldSnapshot &w, Team kicker) const
    {
        int kickers_in_circle = 0;
        for (const auto &rb : w.robots) {
            if (!robot_on_field(rb.position, f)) {
                continue;
            }
            const double own = side(rb.team) == Side::Left ? -rb.position.x() : rb.position.x();
            const bool in_circle = rb.position.norm() < f.center_circle_radius_m + f.robot_radius_m;
            if (rb.team == kicker && in_circle) {
                ++kickers_in_circle;
                continue;
            }
            if (own < 0.0 || in_circle) {
                return false;
            }
        }
        return kickers_in_circle <= 1;
    }

    // Penalty positions (rule book "Penalty Kick"): the keeper on its goal line, every
    // robot but the kicker 0.4 m behind the penalty mark, nobody touching the ball.
    bool penalty_positions_legal(const WorldSnapshot &w, Team kicker) const
    {
        const Team keeper_team = other_team(kicker);
        const Side goal = side(keeper_team);
        const double s = goal == Side::Left ? -1.0 : 1.0;
        const Eigen::Vector2d mark = f.penalty_mark(goal);
        const double behind = s * mark.x() - r.penalty_behind_mark_m; // towards the goal is +s
        bool kicker_seen = false;
        for (const auto &rb : w.robots) {
            if (!robot_on_field(rb.position, f)) {
                continue;
            }
            if (rb.team == keeper_team && rb.id == team(keeper_team).goalie) {
                if (std::abs(rb.position.x() - s * f.half_length_m()) > f.robot_radius_m) {
                    return false;
                }
                continue;
            }
            if (rb.team == kicker && !kicker_seen && s * rb.position.x() > behind) {
                kicker_seen = true; // the one kicker may stand anywhere
                continue;
            }
            if (s * rb.position.x() > behind) {
                return false;
            }
        }
        return robots_clear(w, std::nullopt, f.robot_radius_m + f.ball_radius_m + r.touch_margin_m);
    }

    // Who places the ball for the restart `after`: its team first, then the other team
    // (Division B: a team that does not place still takes its free kick), then nobody.
    std::optional<Team> first_placer(std::int8_t after)
    {
        std::optional<Team> t = command_team(after);
        if (!t) { // force start: the teams take turns (the rule book draws by chance)
            t = force_start_placer;
            force_start_placer = other_team(force_start_placer);
        }
        if (can_place(*t)) {
            return t;
        }
        if (can_place(other_team(*t))) {
            return other_team(*t);
        }
        return std::nullopt;
    }

    // Ball Placement, rule 4: the ball inside or behind a goal is placed by the referee.
    bool ball_in_or_behind_goal(const WorldSnapshot &w) const
    {
        if (!w.ball) {
            return false;
        }
        const Eigen::Vector3d &b = w.ball->position;
        return std::abs(b.x()) > f.half_length_m() + f.ball_radius_m &&
               std::abs(b.y()) < 0.5 * f.goal_width_m + f.goal_wall_thickness_m + f.ball_radius_m;
    }

    void controller_places_ball(const Eigen::Vector2d &p, ControllerOutput &out, const char *reason)
    {
        sim_control_t m{};
        m.utime = now_us;
        m.run = sim_control_t::RUN_KEEP;
        m.n_robots = 0;
        m.place_ball = true;
        m.ball.x = p.x();
        m.ball.y = p.y();
        m.ball.z = f.ball_radius_m;
        m.carpet = sim_control_t::CARPET_KEEP;
        m.set_realism = false;
        out.place_ball = m;
        ball_placed = true;
        drop_placement(out);
        out.place_reason = reason;
        status = std::string("the game controller placed the ball: ") + reason;
        if (command != R::COMMAND_STOP) {
            set_command(R::COMMAND_STOP, out);
        }
        out.changed = true;
    }

    // A placement under way ends unfinished (neither placed nor failed).
    void drop_placement(ControllerOutput &out)
    {
        if (placing) {
            out.placement_cut = placing;
            placing.reset();
        }
    }

    void start_placement(Team t, const WorldSnapshot &w, ControllerOutput &out)
    {
        placing = t;
        placement_start_us = now_us;
        placement_ball_start = w.ball ? Eigen::Vector2d(w.ball->position.head<2>()) : *designated;
        set_command(team_command(R::COMMAND_BALL_PLACEMENT_YELLOW, t), out);
        out.placement_started = t;
    }

    void continue_with_next(ControllerOutput &out)
    {
        const std::int8_t c = *next;
        status.clear();
        set_command(c, out);
    }

    void end_stage(ControllerOutput &out);
    void begin_stage(std::int8_t s, ControllerOutput &out);
    void update(const WorldSnapshot &w, ControllerOutput &out);
    void handle(const game_event_t &e, const WorldSnapshot &w, ControllerOutput &out);
    void shootout_attempt_done(bool goal, ControllerOutput &out);
    void shootout_next_attempt(ControllerOutput &out);
    void ball_out(const game_event_t &e, ControllerOutput &out);
};

void GameController::Impl::begin_stage(std::int8_t s, ControllerOutput &out)
{
    stage = s;
    out.changed = true;
    in_play = false;
    drop_placement(out); // the stage's end cuts a placement short
    game_events.clear(); // a new stage starts without the last stoppage's events
    for (auto &t : teams) {
        if (s == R::STAGE_NORMAL_SECOND_HALF_PRE || s == R::STAGE_EXTRA_FIRST_HALF_PRE ||
            s == R::STAGE_EXTRA_SECOND_HALF_PRE) {
            // Ball Placement: failures count within one half.
            t.placement_failures = 0;
            t.placement_failures_reached = false;
        }
    }
    switch (s) {
    case R::STAGE_NORMAL_HALF_TIME:
        stage_left_us = r.half_time_us;
        break;
    case R::STAGE_EXTRA_TIME_BREAK:
        stage_left_us = r.extra_break_us;
        break;
    case R::STAGE_EXTRA_HALF_TIME:
        stage_left_us = r.extra_half_time_us;
        break;
    case R::STAGE_PENALTY_SHOOTOUT_BREAK:
        stage_left_us = r.shootout_break_us;
        break;
    default:
        stage_left_us = 0;
    }
    if (is_break(s)) {
        // The teams change ends for the next half at the start of the break and drive
        // there in STOP (no human carries robots in a simulated match); the auto-referee
        // judges nothing during a break.
        if (s != R::STAGE_PENALTY_SHOOTOUT_BREAK) {
            blue_pos = !blue_pos;
            half_kickoff = other_team(half_kickoff);
        }
        next.reset();
        designated.reset();
        status = "break";
        if (command != R::COMMAND_STOP) {
            set_command(R::COMMAND_STOP, out);
        }
        return;
    }
    if (is_pre(s)) {
        kickoff_for(half_kickoff, out, "kick-off");
        return;
    }
    if (s == R::STAGE_PENALTY_SHOOTOUT) {
        shootout_next = cfg.first_kickoff;
        shootout_next_attempt(out);
        return;
    }
    if (s == R::STAGE_POST_GAME) {
        next.reset();
        designated.reset();
        status = "the game is over";
        if (command != R::COMMAND_HALT) {
            set_command(R::COMMAND_HALT, out);
        }
    }
}

void GameController::Impl::end_stage(ControllerOutput &out)
{
    const bool tied = teams[0].score == teams[1].score;
    switch (stage) {
    case R::STAGE_NORMAL_FIRST_HALF:
        ++halves_played;
        begin_stage(R::STAGE_NORMAL_HALF_TIME, out);
        break;
    case R::STAGE_NORMAL_HALF_TIME:
        begin_stage(R::STAGE_NORMAL_SECOND_HALF_PRE, out);
        break;
    case R::STAGE_NORMAL_SECOND_HALF:
        ++halves_played;
        begin_stage(cfg.need_winner && tied ? R::STAGE_EXTRA_TIME_BREAK : R::STAGE_POST_GAME, out);
        break;
    case R::STAGE_EXTRA_TIME_BREAK:
        begin_stage(R::STAGE_EXTRA_FIRST_HALF_PRE, out);
        break;
    case R::STAGE_EXTRA_FIRST_HALF:
        ++halves_played;
        begin_stage(R::STAGE_EXTRA_HALF_TIME, out);
        break;
    case R::STAGE_EXTRA_HALF_TIME:
        begin_stage(R::STAGE_EXTRA_SECOND_HALF_PRE, out);
        break;
    case R::STAGE_EXTRA_SECOND_HALF:
        ++halves_played;
        begin_stage(tied ? R::STAGE_PENALTY_SHOOTOUT_BREAK : R::STAGE_POST_GAME, out);
        break;
    case R::STAGE_PENALTY_SHOOTOUT_BREAK:
        begin_stage(R::STAGE_PENALTY_SHOOTOUT, out);
        break;
    default:
        break;
    }
}

void GameController::Impl::shootout_next_attempt(ControllerOutput &out)
{
    const TeamState &b = team(Team::Blue);
    const TeamState &y = team(Team::Yellow);
    const int n = r.shootout_kicks;
    // Decided: one team cannot catch up within the n kicks, or sudden death after equal kicks.
    const int left_b = std::max(0, n - b.shootout_kicks);
    const int left_y = std::max(0, n - y.shootout_kicks);
    const bool decided_regular =
        b.shootout_goals > y.shootout_goals + left_y || y.shootout_goals > b.shootout_goals + left_b;
    const bool decided_sudden =
        b.shootout_kicks >= n && b.shootout_kicks == y.shootout_kicks && b.shootout_goals != y.shootout_goals;
    if (decided_regular || decided_sudden) {
        begin_stage(R::STAGE_POST_GAME, out);
        return;
    }
    shootout_attempt = true;
    penalty_for(shootout_next, out, "penalty shoot-out");
    shootout_next = other_team(shootout_next);
}

void GameController::Impl::shootout_attempt_done(bool goal, ControllerOutput &out)
{
    if (!shootout_attempt || !restart_team) {
        return;
    }
    TeamState &s = team(*restart_team);
    ++s.shootout_kicks;
    if (goal) {
        ++s.shootout_goals;
    }
    shootout_attempt = false;
    std::ostringstream m;
    m << "shoot-out " << team(Team::Blue).shootout_goals << ":" << team(Team::Yellow).shootout_goals;
    shootout_next_attempt(out);
    status = m.str();
}

void GameController::Impl::update(const WorldSnapshot &w, ControllerOutput &out)
{
    now_us = w.t_us;
    if (w.ball) {
        last_ball = w.ball->position.head<2>();
    } else {
        last_ball.reset();
    }
    const std::int64_t dt = last_t_us ? std::max<std::int64_t>(0, w.t_us - *last_t_us) : 0;
    last_t_us = w.t_us;

    if (stage == R::STAGE_NORMAL_FIRST_HALF_PRE && command == R::COMMAND_HALT && counter == 0 &&
        cfg.start_automatically) {
        begin_stage(R::STAGE_NORMAL_FIRST_HALF_PRE, out);
    }

    // ---- clocks
    if ((is_half(stage) && clock_running()) || is_break(stage)) {
        stage_left_us -= dt;
    }
    if (is_half(stage) && clock_running()) {
        for (int i = 0; i < 2; ++i) {
            auto &cards = teams[i].card_left_us;
            for (auto &c : cards) {
                c -= dt;
            }
            const auto before = cards.size();
            cards.erase(std::remove_if(cards.begin(), cards.end(), [](std::int64_t c) { return c <= 0; }),
                        cards.end());
            if (cards.size() != before) {
                out.changed = true; // a card expired: one more robot allowed
            }
        }
    }
    if (in_play) {
        running_us += dt;
    }
    if (timeout_team) {
        TeamState &s = team(*timeout_team);
        s.timeout_left_us = std::max<std::int64_t>(0, s.timeout_left_us - dt);
        if (s.timeout_left_us == 0) {
            timeout_team.reset();
            status = "timeout over";
            set_command(R::COMMAND_STOP, out);
        }
        return;
    }

    // ---- stage ends
    if (is_break(stage) && stage_left_us <= 0) {
        end_stage(out);
        return;
    }
    if (is_half(stage) && stage_left_us <= 0 && !penalty_restart && !is_penalty_prep(command) &&
        !(next && is_penalty_prep(*next))) {
        // Additional time is allowed for a penalty kick only (rule book "Penalty Kick").
        end_stage(out);
        return;
    }
    if (stage == R::STAGE_POST_GAME) {
        return;
    }

    // ---- the ball entering play after a restart
    if (!in_play && (command == R::COMMAND_NORMAL_START || is_free_kick(command))) {
        if (!ball_ref && w.ball) {
            ball_ref = w.ball->position.head<2>();
        }
        if (ball_ref && w.ball && (w.ball->position.head<2>() - *ball_ref).norm() >= r.in_play_distance_m) {
            start_play();
            out.changed = true;
        } else if (now_us >= action_deadline_us) {
            const Team t = restart_team.value_or(Team::Blue);
            const Eigen::Vector2d at =
                w.ball ? Eigen::Vector2d(w.ball->position.head<2>()) : Eigen::Vector2d(0, 0);
            if (penalty_restart) {
                game_event_t e = make_event(E::TYPE_PENALTY_KICK_FAILED, now_us, t);
                set_location(e, at);
                e.message = "not taken in time";
                e.description = "Penalty Kick: taken within 10 s";
                raise(e, out, true);
                if (stage == R::STAGE_PENALTY_SHOOTOUT) {
                    shootout_attempt_done(false, out);
                } else {
                    free_kick_for(other_team(t), at, out, "penalty kick not taken in time");
                }
            } else {
                game_event_t e = make_event(E::TYPE_NO_PROGRESS_IN_GAME, now_us, t);
                set_location(e, at);
                e.duration = static_cast<float>(us_to_s(now_us - command_t_us));
                e.message = "restart not taken in time";
                e.description = "Lack Of Progress: a kick-off or free kick is taken within 10 s";
                raise(e, out, true);
                free_kick_for(other_team(t), at, out, "restart not taken in time");
            }
            return;
        }
    }
    if (stage == R::STAGE_PENALTY_SHOOTOUT && in_play && shootout_attempt && now_us >= action_deadline_us) {
        game_event_t e = make_event(E::TYPE_PENALTY_KICK_FAILED, now_us, restart_team);
        if (w.ball) {
            set_location(e, w.ball->position.head<2>());
        }
        e.message = "no goal within the time";
        e.description = "Penalty Shoot-Out: the attempt ends after 10 s";
        raise(e, out, true);
        shootout_attempt_done(false, out);
        return;
    }

    // ---- running play: no progress, keeper holding, too many robots
    if (in_play && w.ball) {
        const Eigen::Vector2d b = w.ball->position.head<2>();
        for (Team t : {Team::Blue, Team::Yellow}) {
            auto &since = in_defense_since_us[team_index(t)];
            if (f.in_defense_area(b, side(t))) {
                if (since < 0) {
                    since = now_us;
                } else if (now_us - since >= r.keeper_hold_us) {
                    game_event_t e = make_event(E::TYPE_KEEPER_HELD_BALL, now_us, t);
                    set_location(e, b);
                    e.duration = static_cast<float>(us_to_s(now_us - since));
                    e.description = "Keeper Held Ball: the ball at most 10 s in a defence area";
                    since = -1;
                    e.origin = "game-controller";
                    handle(e, w, out);
                    return;
                }
            } else {
                since = -1;
            }
        }
        if ((b - progress_anchor).norm() > r.no_progress_radius_m) {
            progress_anchor = b;
            progress_since_us = now_us;
        } else if (now_us - progress_since_us >= r.no_progress_us) {
            game_event_t e = make_event(E::TYPE_NO_PROGRESS_IN_GAME, now_us, std::nullopt);
            set_location(e, b);
            e.duration = static_cast<float>(us_to_s(now_us - progress_since_us));
            e.description = "Force Start: lack of progress for 10 s, stop and force start";
            raise(e, out, true);
            stop_then(R::COMMAND_FORCE_START, closest_valid_free_kick_position(b, f, r), out, "no progress");
            return;
        }
    }
    if (in_play || command == R::COMMAND_NORMAL_START || is_free_kick(command)) {
        for (Team t : {Team::Blue, Team::Yellow}) {
            TeamState &s = team(t);
            const int n = robots_on_field(w, t);
            if (n > max_allowed(t)) {
                if (s.too_many_since_us < 0) {
                    s.too_many_since_us = now_us;
                } else if (now_us - s.too_many_since_us >= r.too_many_robots_grace_us) {
                    game_event_t e = make_event(E::TYPE_TOO_MANY_ROBOTS, now_us, t);
                    e.num_robots_allowed = static_cast<int16_t>(max_allowed(t));
                    e.num_robots_on_field = static_cast<int16_t>(n);
                    if (w.ball) {
                        set_end_location(e, w.ball->position.head<2>());
                    }
                    e.description = "Number Of Robots: a carded team takes a robot off";
                    s.too_many_since_us = -1;
                    e.origin = "game-controller";
                    handle(e, w, out);
                    return;
                }
            } else {
                s.too_many_since_us = -1;
            }
        }
    } else {
        for (auto &s : teams) {
            s.too_many_since_us = -1; // the grace starts again when play resumes
        }
    }

    // ---- ball placement
    if (is_placement(command) && placing && designated) {
        const std::int8_t after = next.value_or(std::int8_t{R::COMMAND_FORCE_START});
        const double clearance = after == R::COMMAND_FORCE_START ? r.placement_clearance_force_start_m
                                                                 : r.placement_clearance_free_kick_m;
        if (ball_near(w, *designated, r.placement_tolerance_m) && ball_stationary(w) &&
            robots_clear(w, std::nullopt, clearance)) {
            const Team t = *placing;
            game_event_t e = make_event(E::TYPE_PLACEMENT_SUCCEEDED, now_us, t);
            e.duration = static_cast<float>(us_to_s(now_us - placement_start_us));
            e.precision = static_cast<float>((w.ball->position.head<2>() - *designated).norm());
            e.distance = static_cast<float>((placement_ball_start - *designated).norm());
            e.description = "Ball Placement: within 0.15 m, stationary, robots clear, within 30 s";
            raise(e, out, true);
            out.placement_done = std::make_pair(t, true);
            out.placement_time_s = e.duration;
            team(t).placement_failures = 0;
            placing.reset();
            // The game continues as soon as the ball is placed; a free kick or force start
            // waits in STOP only while robots are too close to the ball.
            const std::int8_t c = *next;
            const bool ready =
                is_kickoff_prep(c) || is_penalty_prep(c) ||
                (is_free_kick(c) && robots_clear(w, other_team(*command_team(c)), r.stop_ball_distance_m)) ||
                (c == R::COMMAND_FORCE_START && robots_clear(w, std::nullopt, r.stop_ball_distance_m));
            if (ready) {
                continue_with_next(out);
            } else {
                set_command(R::COMMAND_STOP, out);
                ball_placed = true; // placed: STOP waits for the robots only
            }
            return;
        }
        if (now_us - placement_start_us > r.placement_time_us) {
            const Team t = *placing;
            TeamState &s = team(t);
            game_event_t e = make_event(E::TYPE_PLACEMENT_FAILED, now_us, t);
            if (w.ball) {
                e.distance = static_cast<float>((w.ball->position.head<2>() - *designated).norm());
                double nearest = std::numeric_limits<double>::infinity();
                for (const auto &rb : w.robots) {
                    if (rb.team == t) {
                        nearest = std::min(nearest, (rb.position - w.ball->position.head<2>()).norm());
                    }
                }
                e.precision = std::isfinite(nearest) ? static_cast<float>(nearest) : 0.0f;
            }
            e.description = "Ball Placement: placed within 30 s";
            raise(e, out, true);
            out.placement_done = std::make_pair(t, false);
            ++s.placement_failures;
            if (s.placement_failures >= r.max_placement_failures) {
                s.placement_failures_reached = true;
            }
            placing.reset();
            const Team other = other_team(t);
            if (placement_round == 0 && can_place(other)) {
                // The other team places; a failed placement gives the free kick to it.
                placement_round = 1;
                original_next = next;
                if (next && is_free_kick(*next)) {
                    next = team_command(R::COMMAND_DIRECT_FREE_YELLOW, other);
                }
                start_placement(other, w, out);
            } else {
                // Neither team placed: the controller places the ball and the game goes on
                // with the original restart.
                if (original_next) {
                    next = original_next;
                }
                controller_places_ball(*designated, out, "no team placed the ball");
            }
        }
        return;
    }

    // ---- continuation from STOP
    if (command == R::COMMAND_STOP && next && !is_break(stage)) {
        const std::int64_t elapsed = now_us - command_t_us;
        if (elapsed < r.stop_min_us) {
            return;
        }
        if (!w.ball) {
            if (ball_missing_since_us < 0) {
                ball_missing_since_us = now_us;
            } else if (now_us - ball_missing_since_us >= r.stop_timeout_us && designated) {
                ball_missing_since_us = -1;
                controller_places_ball(*designated, out, "the ball is not seen");
            }
            return;
        }
        ball_missing_since_us = -1;
        if (designated && !ball_placed && !ball_near(w, *designated, r.placement_tolerance_m)) {
            // Ball Placement, rules 1, 4 and 8: the referee places for kick-offs and
            // penalty kicks, a ball inside or behind a goal, and when no team can.
            const bool set_piece = is_kickoff_prep(*next) || is_penalty_prep(*next);
            if (set_piece && !cfg.teams_place_kickoff_and_penalty) {
                controller_places_ball(*designated, out,
                                       is_kickoff_prep(*next) ? "kick-off" : "penalty kick");
            } else if (ball_in_or_behind_goal(w)) {
                controller_places_ball(*designated, out, "the ball is in or behind a goal");
            } else if (auto t = first_placer(*next)) {
                start_placement(*t, w, out);
            } else {
                controller_places_ball(*designated, out, "no team can place the ball");
            }
            return;
        }
        const bool clear = robots_clear(w, std::nullopt, r.stop_ball_distance_m) && team_sizes_legal(w);
        if (clear || elapsed >= r.stop_timeout_us) {
            continue_with_next(out);
        }
        return;
    }

    // ---- PREPARE_KICKOFF / PREPARE_PENALTY -> NORMAL_START
    if ((is_kickoff_prep(command) || is_penalty_prep(command)) && restart_team) {
        const std::int64_t elapsed = now_us - command_t_us;
        if (elapsed < r.stop_min_us) {
            return;
        }
        const bool legal = is_kickoff_prep(command) ? kickoff_positions_legal(w, *restart_team)
                                                    : penalty_positions_legal(w, *restart_team);
        if ((legal && ball_stationary(w)) || elapsed >= r.prepare_timeout_us) {
            const bool penalty = is_penalty_prep(command);
            set_command(R::COMMAND_NORMAL_START, out);
            penalty_restart = penalty;
            if (penalty) {
                action_deadline_us = now_us + r.penalty_time_us;
            }
        }
    }
}

void GameController::Impl::ball_out(const game_event_t &e, ControllerOutput &out)
{
    const Eigen::Vector2d at(e.location_x, e.location_y);
    const std::optional<Team> toucher = event_team(e);
    if (e.type == E::TYPE_AIMLESS_KICK && toucher) {
        const Eigen::Vector2d kick =
            e.has_kick_location ? Eigen::Vector2d(e.kick_location_x, e.kick_location_y) : at;
        free_kick_for(other_team(*toucher), kick, out, "aimless kick");
        return;
    }
    if (e.type == E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE) {
        const Eigen::Vector2d p = throw_in_position(at, f, r);
        if (toucher) {
            stop_then(team_command(R::COMMAND_DIRECT_FREE_YELLOW, other_team(*toucher)), p, out, "throw-in");
        } else {
            stop_then(R::COMMAND_FORCE_START, p, out, "ball out, nobody touched it");
        }
        return;
    }
    // Goal line: a corner kick when the defending team touched it last, else a goal kick.
    const Side line = at.x() < 0.0 ? Side::Left : Side::Right;
    const Team defender = side(Team::Blue) == line ? Team::Blue : Team::Yellow;
    if (!toucher) {
        stop_then(R::COMMAND_FORCE_START, goal_kick_position(at, line, f, r), out,
                  "ball out, nobody touched it");
    } else if (*toucher == defender) {
        stop_then(team_command(R::COMMAND_DIRECT_FREE_YELLOW, other_team(defender)),
                  corner_kick_position(at, line, f, r), out, "corner kick");
    } else {
        stop_then(team_command(R::COMMAND_DIRECT_FREE_YELLOW, defender), goal_kick_position(at, line, f, r),
                  out, "goal kick");
    }
}

void GameController::Impl::handle(const game_event_t &e0, const WorldSnapshot &w, ControllerOutput &out)
{
    now_us = std::max(now_us, w.t_us);
    game_event_t e = e0;
    const std::optional<Team> t = event_team(e);
    const bool stopped = command == R::COMMAND_HALT || command == R::COMMAND_STOP || is_placement(command) ||
                         is_timeout(command) || is_break(stage) || stage == R::STAGE_POST_GAME;
    const Eigen::Vector2d ball = w.ball ? Eigen::Vector2d(w.ball->position.head<2>()) : Eigen::Vector2d(0, 0);
    const Eigen::Vector2d at = e.has_location ? Eigen::Vector2d(e.location_x, e.location_y) : ball;

    if (e.type == E::TYPE_POSSIBLE_GOAL) {
        raise(e, out, false);
        if (stopped || !t) {
            return;
        }
        // Scoring Goals: valid unless the ball went above 0.15 m after the scorer's last
        // touch, the scorer had too many robots, or committed a non-stopping foul within
        // 2 s; none of these apply to penalty kicks.
        std::string invalid;
        if (!penalty_restart) {
            if (e.max_ball_height > r.goal_max_height_m) {
                std::ostringstream m;
                m << "the ball reached " << e.max_ball_height << " m, above " << r.goal_max_height_m << " m";
                invalid = m.str();
            } else if (e.num_robots_on_field > max_allowed(*t)) {
                invalid = "the scoring team had more robots than allowed";
            } else if (now_us - team(*t).last_non_stopping_foul_us < r.no_goal_after_foul_us) {
                invalid = "the scoring team committed a non-stopping foul within 2 s";
            }
        }
        if (!invalid.empty()) {
            game_event_t g = e;
            g.type = E::TYPE_INVALID_GOAL;
            g.message = invalid;
            g.description = "Scoring Goals: an invalid goal restarts as a ball over the goal line";
            raise(g, out, true);
            game_event_t as_out = e;
            as_out.type = E::TYPE_BALL_LEFT_FIELD_GOAL_LINE;
            as_out.by_team = e.kicking_team;
            ball_out(as_out, out);
            return;
        }
        game_event_t g = e;
        g.type = E::TYPE_GOAL;
        g.description = "Scoring Goals: the whole ball in the goal between the posts, below the goal height";
        raise(g, out, true);
        if (stage == R::STAGE_PENALTY_SHOOTOUT) {
            shootout_attempt_done(true, out);
            return;
        }
        ++team(*t).score;
        out.goal = g;
        kickoff_for(other_team(*t), out, "goal");
        return;
    }

    raise(e, out, false);
    if (stage == R::STAGE_PENALTY_SHOOTOUT && !stopped) {
        const EventKind k = event_kind(e.type);
        if (k == EventKind::BallOut || k == EventKind::StoppingFoul || k == EventKind::StoppingOffence) {
            shootout_attempt_done(false, out);
        }
        return;
    }
    switch (event_kind(e.type)) {
    case EventKind::Info:
        return;
    case EventKind::BallOut:
        if (!stopped) {
            ball_out(e, out);
        }
        return;
    case EventKind::NonStoppingFoul:
        if (e.type == E::TYPE_BOT_CRASH_DRAWN) {
            for (Team x : {Team::Blue, Team::Yellow}) {
                team(x).last_non_stopping_foul_us = now_us;
                count_foul(x, e, out);
            }
        } else if (t) {
            team(*t).last_non_stopping_foul_us = now_us;
            count_foul(*t, e, out);
        }
        return;
    case EventKind::OutOfPlayFoul:
        if (t && is_sanctioned_foul(e)) {
            count_foul(*t, e, out);
        }
        return;
    case EventKind::StoppingFoul:
        if (t) {
            const int counter_before = counter;
            count_foul(*t, e, out);
            if (!stopped && counter == counter_before) {
                free_kick_for(other_team(*t), at, out, std::string(event_type_name(e.type)));
            }
        }
        return;
    case EventKind::StoppingOffence:
        if (t && !stopped) {
            free_kick_for(other_team(*t), at, out, std::string(event_type_name(e.type)));
        }
        return;
    case EventKind::Penalty:
        if (t && !stopped) {
            penalty_for(other_team(*t), out, std::string(event_type_name(e.type)));
        }
        return;
    }
}

GameController::GameController(const RefereeConfig &config) : impl_(std::make_unique<Impl>(config)) {}
GameController::~GameController() = default;

void GameController::update(const WorldSnapshot &world, ControllerOutput &out) { impl_->update(world, out); }

void GameController::handle(const game_event_t &event, const WorldSnapshot &world, ControllerOutput &out)
{
    impl_->handle(event, world, out);
}

void GameController::request_timeout(Team team, std::int64_t t_us, ControllerOutput &out)
{
    Impl &m = *impl_;
    m.now_us = std::max(m.now_us, t_us);
    TeamState &s = m.team(team);
    const bool stopped = m.command == R::COMMAND_STOP || m.command == R::COMMAND_HALT;
    if (!stopped || m.timeout_team || s.timeouts <= 0 || s.timeout_left_us <= 0 || !is_half(m.stage)) {
        return;
    }
    --s.timeouts;
    m.timeout_team = team;
    m.status = "timeout";
    m.set_command(team_command(R::COMMAND_TIMEOUT_YELLOW, team), out);
}

void GameController::set_goalie(Team team, int robot_id)
{
    if (robot_id >= 0 && robot_id <= kMaxRobotId) {
        impl_->team(team).goalie = robot_id;
    }
}

GameView GameController::view() const
{
    const Impl &m = *impl_;
    GameView v;
    v.stage = m.stage;
    v.command = m.command;
    v.command_since_us = m.command_t_us;
    v.next_command = m.next;
    v.ball_in_play = m.in_play;
    v.in_play_since_us = m.in_play_since_us;
    v.restart_team = m.command == R::COMMAND_FORCE_START ? std::nullopt : m.restart_team;
    v.placing_team = m.placing;
    v.designated_m = m.designated;
    v.blue_on_positive_half = m.blue_pos;
    v.goalie = {m.teams[0].goalie, m.teams[1].goalie};
    v.max_allowed_bots = {m.max_allowed(Team::Blue), m.max_allowed(Team::Yellow)};
    v.penalty = m.penalty_restart || is_penalty_prep(m.command);
    return v;
}

referee_t GameController::message(std::int64_t t_us) const
{
    const Impl &m = *impl_;
    referee_t msg{};
    msg.utime = t_us;
    msg.packet_timestamp = t_us;
    msg.stage = m.stage;
    msg.stage_time_left_us = (is_half(m.stage) || is_break(m.stage)) ? m.stage_left_us : 0;
    msg.command = m.command;
    msg.command_counter = m.counter;
    msg.command_timestamp = m.command_t_us;
    for (Team t : {Team::Blue, Team::Yellow}) {
        const TeamState &s = m.team(t);
        referee_team_t &o = t == Team::Blue ? msg.blue : msg.yellow;
        o.name = m.cfg.names[team_index(t)];
        o.score = s.score;
        o.red_cards = s.red_cards;
        o.yellow_cards = s.yellow_cards;
        o.yellow_card_times_us = s.card_left_us;
        o.n_yellow_card_times = static_cast<int16_t>(s.card_left_us.size());
        o.timeouts = s.timeouts;
        o.timeout_time_us = s.timeout_left_us;
        o.goalie = static_cast<int8_t>(s.goalie);
        o.foul_counter = s.fouls;
        o.ball_placement_failures = s.placement_failures;
        o.can_place_ball = m.can_place(t);
        o.max_allowed_bots = m.max_allowed(t);
        o.ball_placement_failures_reached = s.placement_failures_reached;
    }
    msg.has_designated_position = m.designated.has_value();
    if (m.designated) {
        msg.designated_x_mm = m.designated->x() * kMmPerM;
        msg.designated_y_mm = m.designated->y() * kMmPerM;
    }
    msg.blue_team_on_positive_half = m.blue_pos;
    msg.has_next_command = m.next.has_value();
    msg.next_command = m.next.value_or(0);
    if (is_placement(m.command)) {
        msg.current_action_time_remaining_us =
            m.placement_start_us + m.cfg.rules.placement_time_us - m.now_us;
    } else if (m.action_timed && !m.in_play) {
        msg.current_action_time_remaining_us = m.action_deadline_us - m.now_us;
    } else {
        msg.current_action_time_remaining_us = 0;
    }
    msg.game_events = m.game_events;
    msg.n_game_events = static_cast<int16_t>(m.game_events.size());
    msg.status_message = m.status;
    return msg;
}

bool GameController::finished() const { return impl_->stage == R::STAGE_POST_GAME; }
int GameController::score(Team t) const { return impl_->team(t).score; }
int GameController::halves_played() const { return impl_->halves_played; }
std::int64_t GameController::running_us() const { return impl_->running_us; }
std::array<int, 2> GameController::shootout_goals() const
{
    return {impl_->teams[0].shootout_goals, impl_->teams[1].shootout_goals};
}

} // namespace skuba::referee
