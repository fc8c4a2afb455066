// Teams, sides and the two frames every component uses.
//
// Field frame: origin at the centre of the field, x along the long axis, y to the left
// when looking along +x, angles counter-clockwise from +x (SSL-Vision's frame, in
// metres and radians here). Team frame: the field frame turned so that the team attacks
// towards +x (its own goal at -x); identical to the field frame for the team whose goal
// is at -x.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "common/constants.hpp"

namespace skuba {

// The radio's, LCM's and the league's numbering (Referee message: YELLOW = 1, BLUE = 2
// is the league's Team enum; this is the index used by the project's messages).
enum class Team : std::int8_t { Blue = 0, Yellow = 1 };

constexpr int team_index(Team t) { return static_cast<int>(t); }
constexpr Team other_team(Team t) { return t == Team::Blue ? Team::Yellow : Team::Blue; }
constexpr std::string_view team_name(Team t) { return t == Team::Blue ? "blue" : "yellow"; }
// "blue" or "yellow" (lower case); nullopt for anything else.
std::optional<Team> parse_team(std::string_view name);

// Which goal a team defends: the one at -x (Side::Left) or at +x (Side::Right).
enum class Side : std::int8_t { Left = 0, Right = 1 };

constexpr Side opposite(Side s) { return s == Side::Left ? Side::Right : Side::Left; }
constexpr std::string_view side_name(Side s) { return s == Side::Left ? "left" : "right"; }
std::optional<Side> parse_side(std::string_view name);

// The side a team defends given the referee's blue_team_on_positive_half.
constexpr Side side_of(Team t, bool blue_on_positive_half)
{
    const bool positive = (t == Team::Blue) == blue_on_positive_half;
    return positive ? Side::Right : Side::Left;
}

// Field frame <-> team frame for a team defending `side`.
class TeamFrame {
public:
    constexpr explicit TeamFrame(Side side = Side::Left) : side_(side) {}

    constexpr Side side() const { return side_; }
    constexpr double sign() const { return side_ == Side::Left ? 1.0 : -1.0; }

    Eigen::Vector2d to_team(const Eigen::Vector2d &field) const { return sign() * field; }
    Eigen::Vector2d to_field(const Eigen::Vector2d &team) const { return sign() * team; }
    // Angles and directions turn by 180 degrees for Side::Right.
    double angle_to_team(double field_rad) const
    {
        return wrap_angle(side_ == Side::Left ? field_rad : field_rad + kPi);
    }
    double angle_to_field(double team_rad) const { return angle_to_team(team_rad); }

private:
    Side side_;
};

// Kicks, as the strategy asks for them, the radio carries them and the plant fires them.
enum class KickKind : std::int8_t { None = 0, Flat = 1, Chip = 2 };

} // namespace skuba
