#include "referee/events.hpp"

#include <string>

namespace skuba::referee {

namespace {

using E = game_event_t;

struct TypeInfo {
    EventType type;
    const char *name;
    EventKind kind;
    bool foul;
};

// The league's GameEvent.Type list (ssl_gc_game_event.proto) and what the game controller
// does with each (rule book "Offenses"; docs/referee.md, "Game events").
constexpr TypeInfo kTypes[] = {
    {E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE, "BALL_LEFT_FIELD_TOUCH_LINE", EventKind::BallOut, false},
    {E::TYPE_BALL_LEFT_FIELD_GOAL_LINE, "BALL_LEFT_FIELD_GOAL_LINE", EventKind::BallOut, false},
    {E::TYPE_AIMLESS_KICK, "AIMLESS_KICK", EventKind::BallOut, false},
    {E::TYPE_ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA, "ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA",
     EventKind::OutOfPlayFoul, true},
    {E::TYPE_DEFENDER_IN_DEFENSE_AREA, "DEFENDER_IN_DEFENSE_AREA", EventKind::Penalty, false},
    {E::TYPE_BOUNDARY_CROSSING, "BOUNDARY_CROSSING", EventKind::StoppingFoul, true},
    {E::TYPE_KEEPER_HELD_BALL, "KEEPER_HELD_BALL", EventKind::StoppingFoul, true},
    {E::TYPE_BOT_DRIBBLED_BALL_TOO_FAR, "BOT_DRIBBLED_BALL_TOO_FAR", EventKind::StoppingFoul, true},
    {E::TYPE_BOT_PUSHED_BOT, "BOT_PUSHED_BOT", EventKind::StoppingFoul, true},
    {E::TYPE_BOT_HELD_BALL_DELIBERATELY, "BOT_HELD_BALL_DELIBERATELY", EventKind::StoppingFoul, true},
    {E::TYPE_BOT_TIPPED_OVER, "BOT_TIPPED_OVER", EventKind::StoppingFoul, true},
    {E::TYPE_BOT_DROPPED_PARTS, "BOT_DROPPED_PARTS", EventKind::StoppingFoul, true},
    {E::TYPE_ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA, "ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA",
     EventKind::NonStoppingFoul, true},
    {E::TYPE_BOT_KICKED_BALL_TOO_FAST, "BOT_KICKED_BALL_TOO_FAST", EventKind::NonStoppingFoul, true},
    {E::TYPE_BOT_CRASH_UNIQUE, "BOT_CRASH_UNIQUE", EventKind::NonStoppingFoul, true},
    {E::TYPE_BOT_CRASH_DRAWN, "BOT_CRASH_DRAWN", EventKind::NonStoppingFoul, true},
    {E::TYPE_DEFENDER_TOO_CLOSE_TO_KICK_POINT, "DEFENDER_TOO_CLOSE_TO_KICK_POINT", EventKind::OutOfPlayFoul,
     true},
    {E::TYPE_BOT_TOO_FAST_IN_STOP, "BOT_TOO_FAST_IN_STOP", EventKind::OutOfPlayFoul, true},
    {E::TYPE_BOT_INTERFERED_PLACEMENT, "BOT_INTERFERED_PLACEMENT", EventKind::OutOfPlayFoul, true},
    {E::TYPE_EXCESSIVE_BOT_SUBSTITUTION, "EXCESSIVE_BOT_SUBSTITUTION", EventKind::OutOfPlayFoul, true},
    {E::TYPE_POSSIBLE_GOAL, "POSSIBLE_GOAL", EventKind::Info, false},
    {E::TYPE_GOAL, "GOAL", EventKind::Info, false},
    {E::TYPE_INVALID_GOAL, "INVALID_GOAL", EventKind::Info, false},
    {E::TYPE_ATTACKER_DOUBLE_TOUCHED_BALL, "ATTACKER_DOUBLE_TOUCHED_BALL", EventKind::StoppingOffence, false},
    {E::TYPE_PLACEMENT_SUCCEEDED, "PLACEMENT_SUCCEEDED", EventKind::Info, false},
    {E::TYPE_PENALTY_KICK_FAILED, "PENALTY_KICK_FAILED", EventKind::Info, false},
    {E::TYPE_NO_PROGRESS_IN_GAME, "NO_PROGRESS_IN_GAME", EventKind::Info, false},
    {E::TYPE_PLACEMENT_FAILED, "PLACEMENT_FAILED", EventKind::Info, false},
    {E::TYPE_MULTIPLE_CARDS, "MULTIPLE_CARDS", EventKind::Info, false},
    {E::TYPE_MULTIPLE_FOULS, "MULTIPLE_FOULS", EventKind::Info, false},
    {E::TYPE_BOT_SUBSTITUTION, "BOT_SUBSTITUTION", EventKind::Info, false},
    {E::TYPE_TOO_MANY_ROBOTS, "TOO_MANY_ROBOTS", EventKind::StoppingOffence, false},
    {E::TYPE_CHALLENGE_FLAG, "CHALLENGE_FLAG", EventKind::Info, false},
    {E::TYPE_CHALLENGE_FLAG_HANDLED, "CHALLENGE_FLAG_HANDLED", EventKind::Info, false},
    {E::TYPE_EMERGENCY_STOP, "EMERGENCY_STOP", EventKind::Info, false},
    {E::TYPE_UNSPORTING_BEHAVIOR_MINOR, "UNSPORTING_BEHAVIOR_MINOR", EventKind::Info, false},
    {E::TYPE_UNSPORTING_BEHAVIOR_MAJOR, "UNSPORTING_BEHAVIOR_MAJOR", EventKind::Info, false},
};

const TypeInfo *find(EventType type)
{
    for (const auto &t : kTypes) {
        if (t.type == type) {
            return &t;
        }
    }
    return nullptr;
}

} // namespace

EventKind event_kind(EventType type)
{
    const TypeInfo *t = find(type);
    return t ? t->kind : EventKind::Info;
}

std::string_view event_type_name(EventType type)
{
    const TypeInfo *t = find(type);
    return t ? t->name : "UNKNOWN";
}

bool counts_as_foul(EventType type)
{
    const TypeInfo *t = find(type);
    return t && t->foul;
}

bool is_sanctioned_foul(const game_event_t &e)
{
    return counts_as_foul(e.type) && e.message.rfind(std::string(kNoSanction), 0) != 0;
}

game_event_t make_event(EventType type, std::int64_t t_us, std::optional<Team> by_team, int by_bot)
{
    game_event_t e{};
    e.utime = t_us;
    e.type = type;
    e.origin = "auto-referee";
    e.by_team = by_team ? static_cast<int8_t>(team_index(*by_team)) : game_event_t::TEAM_UNKNOWN;
    e.by_bot = static_cast<int8_t>(by_bot);
    e.victim_bot = -1;
    e.kicking_team = game_event_t::TEAM_UNKNOWN;
    return e;
}

void set_location(game_event_t &e, const Eigen::Vector2d &p)
{
    e.has_location = true;
    e.location_x = p.x();
    e.location_y = p.y();
}

void set_kick_location(game_event_t &e, const Eigen::Vector2d &p)
{
    e.has_kick_location = true;
    e.kick_location_x = p.x();
    e.kick_location_y = p.y();
}

void set_end_location(game_event_t &e, const Eigen::Vector2d &p)
{
    e.has_end_location = true;
    e.end_location_x = p.x();
    e.end_location_y = p.y();
}

std::optional<Team> event_team(const game_event_t &e)
{
    if (e.by_team == game_event_t::TEAM_BLUE) {
        return Team::Blue;
    }
    if (e.by_team == game_event_t::TEAM_YELLOW) {
        return Team::Yellow;
    }
    return std::nullopt;
}

} // namespace skuba::referee
