// How one match is refereed: the rules' numbers, the field, the teams.
#pragma once

#include <array>
#include <string>

#include "common/field_geometry.hpp"
#include "common/team.hpp"
#include "referee/rules.hpp"

namespace skuba::referee {

struct RefereeConfig {
    FieldGeometry field;             // the one field structure (Division B defaults)
    Rules rules;                     // every number of the rule book (rules.hpp); half_us, half_time_us, ...
    bool need_winner = false;        // a draw after the second half goes to extra time, then a shoot-out
    Team first_kickoff = Team::Blue; // kicks off the first half; the other team the second
    bool blue_on_positive_half = false; // in the first half; the teams change ends at half time
    std::array<int, 2> goalie{0, 0};    // keeper robot ids, by team_index
    std::array<std::string, 2> names{"Blue", "Yellow"};
    std::array<bool, 2> can_place_ball{true, true}; // Division B teams may opt out of placing
    bool start_automatically = true;                // leave the initial HALT at the first world snapshot
    // The rule book stops the game clock (and yellow cards) in HALT, STOP and ball
    // placement; true lets it run there too (shorter matches in simulated time).
    bool clock_runs_in_stoppages = false;
    // Ball Placement, rule 1: the referee places the ball for kick-offs and penalty kicks
    // (here the game controller, counted as its placement); true lets the teams place it.
    bool teams_place_kickoff_and_penalty = false;

    // Empty when usable; otherwise one message naming the first bad value and the
    // allowed range ("half_us: 0 s is outside 1 s .. 3600 s").
    std::string validate() const;
};

} // namespace skuba::referee
