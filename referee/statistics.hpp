// What a match summary needs from the referee, gathered as the match runs, and the
// summary as JSON (schema in docs/referee.md, "Summary JSON").
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "common/team.hpp"
#include "referee/world.hpp"
#include "skuba/game_event_t.hpp"
#include "skuba/referee_t.hpp"

namespace skuba::referee {

struct GoalRecord {
    double t_s = 0.0;       // simulated time
    Team team = Team::Blue; // the team credited
    int robot_id = -1;      // the kicker, -1 unknown
    int8_t stage = 0;
};

struct CardRecord {
    double t_s = 0.0;
    Team team = Team::Blue;
    bool red = false;
    std::string reason; // the event type that led to it
};

struct PlacementRecord {
    int attempted = 0;
    int succeeded = 0;
    int failed = 0;
    int cut = 0;               // ended unfinished: the half's end or a new stoppage came first
    double total_time_s = 0.0; // of the succeeded ones
};

class MatchStatistics {
public:
    MatchStatistics(double stalled_radius_m, std::int64_t stalled_window_us);

    // One step: the world, the message after the step, the events of the step, the
    // team last touching the ball, the shots of the step, whether play was running.
    void observe(const WorldSnapshot &world, const referee_t &msg, const std::vector<game_event_t> &events,
                 std::optional<Team> last_touch, int shots_blue, int shots_yellow, bool running);
    void placement_started(Team t);
    void placement_done(Team t, bool success, double time_s);
    void placement_cut(Team t);
    void auto_placement(const std::string &reason)
    {
        ++auto_placements_;
        ++auto_placement_reasons[reason];
    }
    std::map<std::string, int> auto_placement_reasons;
    void finish(); // closes the open stall window (call once at the end)

    std::array<int, 2> score{0, 0};
    std::vector<GoalRecord> goals;
    std::array<int, 2> shots{0, 0};
    std::array<double, 2> possession_s{0.0, 0.0};
    std::map<std::string, std::array<int, 2>>
        events; // type name -> per team (unknown team: both columns untouched, see other)
    std::map<std::string, int> events_no_team;
    std::map<std::string, std::array<int, 2>> fouls;
    std::vector<CardRecord> cards;
    std::array<PlacementRecord, 2> placements{};
    int auto_placements() const { return auto_placements_; }
    double simulated_s = 0.0;
    double running_s = 0.0;
    double stalled_s = 0.0;
    int halves_played = 0;
    int8_t final_stage = 0;
    InputCounters input;

private:
    double stalled_radius_m_;
    std::int64_t stalled_window_us_;
    int auto_placements_ = 0;
    std::optional<std::int64_t> last_t_us_;
    std::optional<std::int64_t> stall_t0_us_;
    std::int64_t stall_last_us_ = 0;
    Eigen::Vector2d stall_anchor_{0.0, 0.0};
    std::array<int, 2> last_yellow_{0, 0};
    std::array<int, 2> last_red_{0, 0};
    void close_stall();
};

// The summary as one JSON object (schema_version 1). `extra` holds further members the
// caller adds, each as a key and an already encoded JSON value (seed, wall_s, radio ...).
std::string summary_json(const MatchStatistics &stats,
                         const std::vector<std::pair<std::string, std::string>> &extra = {});
// Writes summary_json to `path`; false (and errno set) when the file cannot be written.
bool write_summary_json(const std::string &path, const MatchStatistics &stats,
                        const std::vector<std::pair<std::string, std::string>> &extra = {});

} // namespace skuba::referee
