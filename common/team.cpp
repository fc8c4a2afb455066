#include "common/team.hpp"

namespace skuba {

std::optional<Team> parse_team(std::string_view name)
{
    if (name == "blue") {
        return Team::Blue;
    }
    if (name == "yellow") {
        return Team::Yellow;
    }
    return std::nullopt;
}

std::optional<Side> parse_side(std::string_view name)
{
    if (name == "left") {
        return Side::Left;
    }
    if (name == "right") {
        return Side::Right;
    }
    return std::nullopt;
}

} // namespace skuba
