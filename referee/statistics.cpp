#include "referee/statistics.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "common/constants.hpp"
#include "referee/events.hpp"

namespace skuba::referee {

MatchStatistics::MatchStatistics(double stalled_radius_m, std::int64_t stalled_window_us)
    : stalled_radius_m_(stalled_radius_m), stalled_window_us_(stalled_window_us)
{
}

void MatchStatistics::close_stall()
{
    if (stall_t0_us_ && stall_last_us_ - *stall_t0_us_ >= stalled_window_us_) {
        stalled_s += us_to_s(stall_last_us_ - *stall_t0_us_);
    }
    stall_t0_us_.reset();
}

void MatchStatistics::observe(const WorldSnapshot &world, const referee_t &msg,
                              const std::vector<game_event_t> &evs, std::optional<Team> last_touch,
                              int shots_blue, int shots_yellow, bool running)
{
    const std::int64_t dt = last_t_us_ ? std::max<std::int64_t>(0, world.t_us - *last_t_us_) : 0;
    last_t_us_ = world.t_us;
    simulated_s += us_to_s(dt);
    final_stage = msg.stage;
    score = {msg.blue.score, msg.yellow.score};
    shots[0] += shots_blue;
    shots[1] += shots_yellow;

    if (running) {
        running_s += us_to_s(dt);
        if (last_touch) {
            possession_s[team_index(*last_touch)] += us_to_s(dt);
        }
        // Stalled: stretches of running play of at least the window in which the ball
        // stays within the radius of where the stretch began.
        if (world.ball) {
            const Eigen::Vector2d b = world.ball->position.head<2>();
            if (!stall_t0_us_ || (b - stall_anchor_).norm() > stalled_radius_m_) {
                stall_last_us_ = world.t_us; // the stall lasted until the ball left the radius
                close_stall();
                stall_t0_us_ = world.t_us;
                stall_anchor_ = b;
            }
            stall_last_us_ = world.t_us;
        }
    } else {
        if (stall_t0_us_) {
            stall_last_us_ = world.t_us; // running play lasted until this sample
        }
        close_stall();
    }

    for (const auto &e : evs) {
        const std::string name(event_type_name(e.type));
        const std::optional<Team> t = event_team(e);
        if (t) {
            events[name][team_index(*t)] += 1;
        } else {
            events_no_team[name] += 1;
        }
        if (is_sanctioned_foul(e)) {
            if (e.type == game_event_t::TYPE_BOT_CRASH_DRAWN) {
                fouls[name][0] += 1;
                fouls[name][1] += 1;
            } else if (t) {
                fouls[name][team_index(*t)] += 1;
            }
        }
        if (e.type == game_event_t::TYPE_GOAL && t) {
            GoalRecord g;
            g.t_s = us_to_s(world.t_us);
            g.team = *t;
            g.robot_id = e.by_bot;
            g.stage = msg.stage;
            goals.push_back(g);
        }
    }
    for (Team t : {Team::Blue, Team::Yellow}) {
        const referee_team_t &ti = t == Team::Blue ? msg.blue : msg.yellow;
        const int i = team_index(t);
        const std::string reason = "MULTIPLE_FOULS"; // the only yellow card the referee gives
        while (last_yellow_[i] < ti.yellow_cards) {
            ++last_yellow_[i];
            cards.push_back({us_to_s(world.t_us), t, false, reason});
        }
        while (last_red_[i] < ti.red_cards) {
            ++last_red_[i];
            cards.push_back({us_to_s(world.t_us), t, true, "RED_CARD"});
        }
    }
}

void MatchStatistics::placement_started(Team t) { ++placements[team_index(t)].attempted; }

void MatchStatistics::placement_done(Team t, bool success, double time_s)
{
    PlacementRecord &p = placements[team_index(t)];
    if (success) {
        ++p.succeeded;
        p.total_time_s += time_s;
    } else {
        ++p.failed;
    }
}

void MatchStatistics::placement_cut(Team t) { ++placements[team_index(t)].cut; }

void MatchStatistics::finish() { close_stall(); }

namespace {

std::string quoted(const std::string &s)
{
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            o += buf;
        } else {
            o += c;
        }
    }
    return o + "\"";
}

std::string num(double v)
{
    if (!std::isfinite(v)) {
        return "null";
    }
    std::ostringstream s;
    s << std::setprecision(10) << v;
    return s.str();
}

std::string per_team(double blue, double yellow)
{
    return "{\"blue\": " + num(blue) + ", \"yellow\": " + num(yellow) + "}";
}

std::string per_team_map(const std::map<std::string, std::array<int, 2>> &m,
                         const std::map<std::string, int> *none)
{
    std::string o = "{";
    bool first = true;
    for (const auto &[name, v] : m) {
        o += (first ? "" : ", ") + quoted(name) + ": " + per_team(v[0], v[1]);
        first = false;
    }
    if (none) {
        for (const auto &[name, v] : *none) {
            o += (first ? "" : ", ") + quoted(name) + ": {\"none\": " + std::to_string(v) + "}";
            first = false;
        }
    }
    return o + "}";
}

} // namespace

std::string summary_json(const MatchStatistics &stats,
                         const std::vector<std::pair<std::string, std::string>> &extra)
{
    MatchStatistics st = stats;
    st.finish(); // a stall still open at the end counts
    std::ostringstream o;
    o << "{\n";
    o << "  \"schema_version\": 1,\n";
    for (const auto &[k, v] : extra) {
        o << "  " << quoted(k) << ": " << v << ",\n";
    }
    o << "  \"halves_played\": " << st.halves_played << ",\n";
    o << "  \"final_stage\": " << static_cast<int>(st.final_stage) << ",\n";
    o << "  \"simulated_s\": " << num(st.simulated_s) << ",\n";
    o << "  \"running_s\": " << num(st.running_s) << ",\n";
    o << "  \"stalled_s\": " << num(st.stalled_s) << ",\n";
    o << "  \"score\": " << per_team(st.score[0], st.score[1]) << ",\n";
    o << "  \"goals\": [";
    for (std::size_t i = 0; i < st.goals.size(); ++i) {
        const auto &g = st.goals[i];
        o << (i ? ", " : "") << "{\"t_s\": " << num(g.t_s)
          << ", \"team\": " << quoted(std::string(team_name(g.team))) << ", \"robot_id\": " << g.robot_id
          << ", \"stage\": " << static_cast<int>(g.stage) << "}";
    }
    o << "],\n";
    o << "  \"shots\": " << per_team(st.shots[0], st.shots[1]) << ",\n";
    const double touched = st.possession_s[0] + st.possession_s[1];
    o << "  \"possession\": "
      << (touched > 0.0 ? per_team(st.possession_s[0] / touched, st.possession_s[1] / touched)
                        : per_team(0.0, 0.0))
      << ",\n";
    o << "  \"events\": " << per_team_map(st.events, &st.events_no_team) << ",\n";
    o << "  \"fouls\": " << per_team_map(st.fouls, nullptr) << ",\n";
    o << "  \"cards\": [";
    for (std::size_t i = 0; i < st.cards.size(); ++i) {
        const auto &c = st.cards[i];
        o << (i ? ", " : "") << "{\"t_s\": " << num(c.t_s)
          << ", \"team\": " << quoted(std::string(team_name(c.team)))
          << ", \"color\": " << quoted(c.red ? "red" : "yellow") << ", \"reason\": " << quoted(c.reason)
          << "}";
    }
    o << "],\n";
    o << "  \"placements\": {";
    for (Team t : {Team::Blue, Team::Yellow}) {
        const auto &p = st.placements[team_index(t)];
        o << (t == Team::Blue ? "" : ", ") << quoted(std::string(team_name(t)))
          << ": {\"attempted\": " << p.attempted << ", \"succeeded\": " << p.succeeded
          << ", \"failed\": " << p.failed << ", \"cut_short\": " << p.cut
          << ", \"mean_time_s\": " << (p.succeeded ? num(p.total_time_s / p.succeeded) : "null") << "}";
    }
    o << "},\n";
    o << "  \"auto_placements\": " << st.auto_placements() << ",\n";
    o << "  \"auto_placement_reasons\": {";
    {
        bool first = true;
        for (const auto &[why, n] : st.auto_placement_reasons) {
            o << (first ? "" : ", ") << quoted(why) << ": " << n;
            first = false;
        }
    }
    o << "},\n";
    o << "  \"referee_input\": {\"frames\": " << st.input.frames
      << ", \"frames_dropped\": " << st.input.frames_dropped
      << ", \"robots_dropped\": " << st.input.robots_dropped
      << ", \"balls_dropped\": " << st.input.balls_dropped << "}\n";
    o << "}\n";
    return o.str();
}

bool write_summary_json(const std::string &path, const MatchStatistics &stats,
                        const std::vector<std::pair<std::string, std::string>> &extra)
{
    std::ofstream f(path);
    if (!f) {
        return false;
    }
    f << summary_json(stats, extra);
    return static_cast<bool>(f);
}

} // namespace skuba::referee
