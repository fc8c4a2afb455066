// Positions the rules prescribe, on the shared field geometry (common/field_geometry.hpp).
#pragma once

#include <Eigen/Core>

#include "common/field_geometry.hpp"
#include "common/team.hpp"
#include "referee/rules.hpp"

namespace skuba::referee {

// Direct Free Kick: the closest position at least free_kick_line_margin_m from every
// field line and free_kick_defense_margin_m from either defence area.
Eigen::Vector2d closest_valid_free_kick_position(const Eigen::Vector2d &p, const FieldGeometry &field,
                                                 const Rules &rules);
// Throw-In: throw_in_offset_m in from the touch line where the ball crossed it, at least
// that far from the goal lines (then made valid as above).
Eigen::Vector2d throw_in_position(const Eigen::Vector2d &crossing, const FieldGeometry &field,
                                  const Rules &rules);
// Goal Kick: goal_kick_offset_m from the goal line of `side`, 0.2 m from the closer
// touch line (the one on the side where the ball crossed).
Eigen::Vector2d goal_kick_position(const Eigen::Vector2d &crossing, Side side, const FieldGeometry &field,
                                   const Rules &rules);
// Corner Kick: corner_kick_offset_m from the goal line of `side` and from the closer touch line.
Eigen::Vector2d corner_kick_position(const Eigen::Vector2d &crossing, Side side, const FieldGeometry &field,
                                     const Rules &rules);

// The goal line x of `side` (negative for Side::Left).
double goal_line_x(Side side, const FieldGeometry &field);

// A robot counts as on the field while any part of it is inside the field lines (a robot
// taken off stands wholly outside them, or is absent from the world).
bool robot_on_field(const Eigen::Vector2d &p, const FieldGeometry &field);

} // namespace skuba::referee

namespace skuba::referee {

// How far p lies inside the defence area of `side` (distance to its boundary; <= 0 outside).
double defense_area_depth_inside(const Eigen::Vector2d &p, Side side, const FieldGeometry &field);
// Distance from p to the segment a-b.
double distance_to_segment(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b);

} // namespace skuba::referee
