// A match: the simulator (every robot's firmware in the loop), the referee and up to two
// AIs composed in one process over one LCM bus (memq:// by default: deterministic, the
// same seed gives the same log bit for bit). The parts are the same code as skuba-sim,
// skuba-referee and skuba-ai and talk LCM the same way; nothing here reaches into a part.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/team.hpp"
#include "lcm_types/bus/bus.hpp"
#include "referee/config.hpp"
#include "referee/referee_node.hpp"
#include "sim/fil/simulation.hpp"

namespace skuba::ai {
class TeamAI;
}
namespace skuba::ssl_log {
class Writer;
class Recorder;
} // namespace skuba::ssl_log
namespace skuba::gc {
class GcProcess;
class CiClient;
class CiBridge;
} // namespace skuba::gc

namespace skuba::match {

struct MatchOptions {
    MatchOptions() { referee.clock_runs_in_stoppages = true; } // docs/match.md, "The game clock"
    sim::SimulationConfig sim;
    referee::RefereeConfig referee;
    std::vector<Team> ai_teams{Team::Blue, Team::Yellow}; // a team without AI stands still
    std::array<bool, 2> simple_policy{false,
                                      false}; // by team_index: the fixed baseline (skuba-ai --policy simple)
    std::string url = "memq://";
    std::string log;          // LCM event log, empty: none
    bool log_full = false;    // false: the compact log (docs/match.md, "Logs")
    std::string summary_path; // summary JSON, empty: none
    std::string report_dir;   // skuba-report output, empty: none
    std::string ssl_log;      // the league's log format (referee, tracker, vision), empty: none
    // An official ssl-game-controller binary run in its CI mode in place of the built-in
    // game controller, the auto-referee its autoref (docs/match.md, "The official game
    // controller"); empty: the built-in one.
    std::string game_controller;
    std::uint16_t gc_ci_port = 10009;
    std::string gc_workdir = "gc-work";
    double gc_connect_timeout_s = 10.0;
    double gc_auto_start_s = 2.0; // NORMAL_START this long after a kick-off/penalty preparation
    int until_goals = 0;          // stop after this many goals (0: play the match out)
    bool progress = false;
    bool fast = true; // false: paced by the wall clock
    bool help = false;
};

// Throws std::invalid_argument naming the bad option and the allowed range.
MatchOptions parse_match_options(int argc, const char *const *argv);
const char *match_usage();

class Match {
public:
    explicit Match(const MatchOptions &options);
    ~Match();
    Match(const Match &) = delete;
    Match &operator=(const Match &) = delete;

    // Plays until the referee's post-game stage (or until_goals goals, or `stop`).
    // Simulated time is capped at three times the nominal match length, in case a
    // stage never ends; the summary then says so (`capped`).
    void run(const std::function<bool()> &stop = [] { return false; });

    int goals() const;
    bool capped() const { return capped_; }
    double wall_s() const { return wall_s_; }
    // The summary (schema: docs/match.md).
    std::string summary_json();
    // One line per figure, for people.
    std::string report_text() const;

    sim::Simulation &simulation() { return *sim_; }
    // The built-in referee (not there with an official game controller: check has_referee()).
    bool has_referee() const { return referee_ != nullptr; }
    referee::RefereeNode &referee() { return *referee_; }
    // The latest referee message, whoever sent it.
    const referee_t &last_referee() const;
    // Why the match stopped early (the official game controller failed), empty otherwise.
    const std::string &error() const { return error_; }
    Bus &bus() { return bus_; }

private:
    std::string status_line() const;
    double game_played_s() const;
    bool finished() const;
    void start_game_controller();
    bool game_controller_failed();
    // The AIs' frames due now: computed concurrently, published in team order.
    void ai_frames();

    MatchOptions opt_;
    Bus bus_;
    std::unique_ptr<sim::Simulation> sim_;
    std::unique_ptr<referee::RefereeNode> referee_;
    std::vector<std::unique_ptr<ai::TeamAI>> teams_;
    std::unique_ptr<ssl_log::Writer> ssl_writer_;
    std::unique_ptr<ssl_log::Recorder> ssl_recorder_;
    std::unique_ptr<gc::GcProcess> gc_process_;
    std::unique_ptr<gc::CiClient> gc_client_;
    std::unique_ptr<gc::CiBridge> gc_bridge_;
    class LeagueAutoref;
    std::unique_ptr<LeagueAutoref> gc_autoref_;
    std::string error_;
    bool capped_ = false;
    double wall_s_ = 0.0;
    // Simulated time under each referee command (name -> s), sampled per run slice.
    std::map<std::string, double> command_s_;
};

} // namespace skuba::match
