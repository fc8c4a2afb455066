// The field as simulator, referee and AI see it: one structure, SSL Division B defaults
// (RoboCup SSL rules, "Field Setup"), metres, field frame (common/team.hpp).
//
//   -x goal (Side::Left)                                      +x goal (Side::Right)
//   +-----------------------------------------------------------------+  y = +width/2
//   |           |                      |                       |      |
//   +---+       |                    .-+-.                     |  +---+
//   |   |defence|                   (  o  ) centre circle      |  |   |
//   +---+ area  |                    '-+-'                     |  +---+
//   |           |                      |                       |      |
//   +-----------------------------------------------------------------+  y = -width/2
//   x = -length/2                     x = 0                       x = +length/2
//
// The boundary (run-off) area of boundary_width_m lies outside the field lines, closed
// by a wall; goals stand behind the goal lines between the posts.
#pragma once

#include <Eigen/Core>

#include "common/team.hpp"

namespace skuba {

enum class DefenseAreaShape : std::int8_t {
    Rectangle, // the current rules: defense_depth_m x defense_width_m in front of each goal
    Stadium,   // SSL 2011 (the seed paper's era): points within defense_radius_m of a
               // defense_stretch_m long segment on the goal line
};

struct FieldGeometry {
    double length_m = 9.0; // between the goal lines (x)
    double width_m = 6.0;  // between the touch lines (y)
    double line_width_m = 0.01;
    double boundary_width_m = 0.3; // field lines to the wall
    double goal_width_m = 1.0;     // between the inner faces of the posts
    double goal_depth_m = 0.18;    // inner depth behind the goal line
    double goal_height_m = 0.16;   // inner height of the goal (its walls and bar)
    double goal_wall_thickness_m = 0.02;
    double wall_height_m = 0.10; // field boundary wall
    double wall_thickness_m = 0.05;
    DefenseAreaShape defense_shape = DefenseAreaShape::Rectangle;
    double defense_depth_m = 1.0;    // rectangle: from the goal line into the field
    double defense_width_m = 2.0;    // rectangle: along the goal line
    double defense_radius_m = 0.8;   // stadium
    double defense_stretch_m = 0.35; // stadium
    double center_circle_radius_m = 0.5;
    double penalty_mark_distance_m = 6.0; // from the centre of the defended goal
    double robot_radius_m = 0.09;         // SSL maximum: 0.18 m diameter
    double robot_height_m = 0.15;
    double ball_radius_m = 0.0215;

    double half_length_m() const { return 0.5 * length_m; }
    double half_width_m() const { return 0.5 * width_m; }

    // Centre of the goal line of the goal on `side`.
    Eigen::Vector2d goal_centre(Side side) const;
    // The penalty mark in front of the goal on `side`.
    Eigen::Vector2d penalty_mark(Side side) const;

    // Inside the field lines, shrunk by margin_m (negative: grown).
    bool in_field(const Eigen::Vector2d &p, double margin_m = 0.0) const;
    // Inside the playing surface up to the walls, shrunk by margin_m.
    bool in_surface(const Eigen::Vector2d &p, double margin_m = 0.0) const;
    // Inside the defence area in front of the goal on `side`, grown by margin_m.
    bool in_defense_area(const Eigen::Vector2d &p, Side side, double margin_m = 0.0) const;
    // Distance from p to the defence area on `side` (0 inside).
    double distance_to_defense_area(const Eigen::Vector2d &p, Side side) const;
};

} // namespace skuba
