// Game events as the referee raises them (skuba::game_event_t, the league's GameEvent
// flattened; type numbers are the league's) and what the game controller does with
// each type.
#pragma once

#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "common/team.hpp"
#include "skuba/game_event_t.hpp"

namespace skuba::referee {

using EventType = int16_t; // game_event_t::TYPE_*

// How the game controller treats a type (rule book "Offenses", "Fouls").
enum class EventKind {
    Info,            // recorded only (possible goal, placement succeeded, ...)
    BallOut,         // stops the game; free kick / goal kick / corner for the other team
    StoppingFoul,    // stops the game, counts a foul, free kick for the other team
    NonStoppingFoul, // counts a foul, the game goes on
    OutOfPlayFoul,   // while the ball is out of play: counts a foul, restart unchanged
    StoppingOffence, // stops the game, free kick for the other team, no foul counted
    Penalty,         // stops the game, penalty kick for the other team
};
EventKind event_kind(EventType type);
// The league's name of a type ("BOT_TOO_FAST_IN_STOP"); "UNKNOWN" for other numbers.
std::string_view event_type_name(EventType type);
// Whether the type counts towards the foul counter (and the summary's "fouls").
bool counts_as_foul(EventType type);

// Events the referee records but does not sanction carry this prefix in `message` (rule
// book "Stop": no automatic sanction for robots too close to the ball in STOP).
inline constexpr std::string_view kNoSanction = "no sanction: ";
// A foul that counts: its type counts and it is not marked kNoSanction.
bool is_sanctioned_foul(const game_event_t &e);

// A game_event_t with every number zeroed, ids -1, no locations.
game_event_t make_event(EventType type, std::int64_t t_us, std::optional<Team> by_team, int by_bot = -1);
void set_location(game_event_t &e, const Eigen::Vector2d &p);
void set_kick_location(game_event_t &e, const Eigen::Vector2d &p);
void set_end_location(game_event_t &e, const Eigen::Vector2d &p);
std::optional<Team> event_team(const game_event_t &e);

} // namespace skuba::referee
