#include "common/field_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace skuba {

namespace {

double side_sign(Side side) { return side == Side::Left ? -1.0 : 1.0; }

} // namespace

Eigen::Vector2d FieldGeometry::goal_centre(Side side) const
{
    return {side_sign(side) * half_length_m(), 0.0};
}

Eigen::Vector2d FieldGeometry::penalty_mark(Side side) const
{
    return {side_sign(side) * (half_length_m() - penalty_mark_distance_m), 0.0};
}

bool FieldGeometry::in_field(const Eigen::Vector2d &p, double margin_m) const
{
    return std::abs(p.x()) <= half_length_m() - margin_m && std::abs(p.y()) <= half_width_m() - margin_m;
}

bool FieldGeometry::in_surface(const Eigen::Vector2d &p, double margin_m) const
{
    return in_field(p, margin_m - boundary_width_m);
}

double FieldGeometry::distance_to_defense_area(const Eigen::Vector2d &p, Side side) const
{
    // Mirror into the +x goal's frame: depth measured from the goal line into the field.
    const double s = side_sign(side);
    const double depth = half_length_m() - s * p.x(); // > 0 in front of the goal line
    const double y = std::abs(p.y());
    if (defense_shape == DefenseAreaShape::Rectangle) {
        // The area is the rectangle depth in [0, defense_depth], |y| <= width/2; behind the
        // goal line it is bounded by the goal line.
        const double dx = depth < 0.0 ? -depth : std::max(0.0, depth - defense_depth_m);
        const double dy = std::max(0.0, y - 0.5 * defense_width_m);
        return std::hypot(dx, dy);
    }
    const double dy = std::max(0.0, y - 0.5 * defense_stretch_m);
    const double dx = std::max(0.0, depth);
    if (depth < 0.0) {
        return std::hypot(-depth, std::max(0.0, y - 0.5 * defense_stretch_m - defense_radius_m));
    }
    return std::max(0.0, std::hypot(dx, dy) - defense_radius_m);
}

bool FieldGeometry::in_defense_area(const Eigen::Vector2d &p, Side side, double margin_m) const
{
    return distance_to_defense_area(p, side) <= margin_m;
}

} // namespace skuba
