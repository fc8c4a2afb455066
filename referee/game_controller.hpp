// The game controller: stages and their clocks, commands, score, cards and their expiry,
// timeouts, the designated position, the next command, and the automatic continuation
// from STOP to the next restart once its conditions hold (robots clear, ball placed, or
// a time limit). It acts on game events (from the auto-referee, events.hpp) and raises
// its own (goal, placement failed / succeeded, multiple fouls / cards, no progress).
//
// Pure and deterministic: every input carries its time (int64 microseconds of one
// clock); nothing reads a clock. The only thing it may do to the world is place the
// ball itself when no team can (a sim_control_t, counted in the summary).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "referee/config.hpp"
#include "referee/world.hpp"
#include "skuba/game_event_t.hpp"
#include "skuba/referee_t.hpp"
#include "skuba/sim_control_t.hpp"

namespace skuba::referee {

// What the auto-referee needs to know of the game state.
struct GameView {
    std::int8_t stage = referee_t::STAGE_NORMAL_FIRST_HALF_PRE;
    std::int8_t command = referee_t::COMMAND_HALT;
    std::int64_t command_since_us = 0;
    std::optional<std::int8_t> next_command;
    bool ball_in_play = false; // running play (after FORCE_START or once a restart moved 0.05 m)
    std::int64_t in_play_since_us = 0;
    std::optional<Team> restart_team;            // the team taking the current kick-off / free kick / penalty
    std::optional<Team> placing_team;            // during BALL_PLACEMENT_*
    std::optional<Eigen::Vector2d> designated_m; // designated position, m
    bool blue_on_positive_half = false;
    std::array<int, 2> goalie{0, 0};
    std::array<int, 2> max_allowed_bots{6, 6};
    bool penalty = false; // the current restart is a penalty kick

    Side side_of(Team t) const { return skuba::side_of(t, blue_on_positive_half); }
};

// What one step of the game controller produced.
struct ControllerOutput {
    std::vector<game_event_t> events;        // events the controller raised or accepted this step
    std::optional<sim_control_t> place_ball; // the controller places the ball itself
    std::string place_reason;                // why (kick-off, penalty kick, no team placed the ball, ...)
    bool changed = false;                    // the referee message changed (besides its clocks)
    std::optional<game_event_t> goal;        // a goal counted this step
    std::optional<Team> placement_started;   // a team was asked to place the ball
    std::optional<std::pair<Team, bool>> placement_done; // a team's placement ended: succeeded?
    double placement_time_s = 0.0;                       // of a succeeded placement
    std::optional<Team>
        placement_cut; // a team's placement ended unfinished: a new stoppage or the stage's end
};

class GameController {
public:
    explicit GameController(const RefereeConfig &config);

    // Advances the clocks to world.t_us and applies every condition that depends on the
    // world alone: the ball entering play, placement done or failed, continuation from
    // STOP / PREPARE_*, stage ends, card expiry, timeouts.
    void update(const WorldSnapshot &world, ControllerOutput &out);
    // Acts on one event raised at world.t_us (auto-referee or operator).
    void handle(const game_event_t &event, const WorldSnapshot &world, ControllerOutput &out);

    // Operator actions (the interface a team / operator connection will use).
    void request_timeout(Team team, std::int64_t t_us, ControllerOutput &out);
    void set_goalie(Team team, int robot_id);

    GameView view() const;
    // The referee message at t_us (clocks as of the last update).
    referee_t message(std::int64_t t_us) const;
    bool finished() const; // POST_GAME
    int score(Team t) const;
    int halves_played() const;
    std::int64_t running_us() const;           // time in running play
    std::array<int, 2> shootout_goals() const; // by team_index

    struct Impl;
    ~GameController();
    GameController(const GameController &) = delete;
    GameController &operator=(const GameController &) = delete;

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace skuba::referee
