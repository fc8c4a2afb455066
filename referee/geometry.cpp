#include "referee/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace skuba::referee {

namespace {

double sign_of(Side side) { return side == Side::Left ? -1.0 : 1.0; }

Eigen::Vector2d clamp_to_field(const Eigen::Vector2d &p, const FieldGeometry &field, double margin)
{
    const double hx = field.half_length_m() - margin;
    const double hy = field.half_width_m() - margin;
    return {std::clamp(p.x(), -hx, hx), std::clamp(p.y(), -hy, hy)};
}

// Pushes p out of the defence area of `side` grown by d (rectangle with rounded corners),
// never towards the goal line.
Eigen::Vector2d push_out_of_defense(const Eigen::Vector2d &p, Side side, const FieldGeometry &field, double d)
{
    const double s = sign_of(side);
    // Work in the +x goal's frame: depth from the goal line into the field.
    const double depth = field.half_length_m() - s * p.x();
    const double y = p.y();
    const double hw = 0.5 * field.defense_width_m;
    const double dd = field.defense_depth_m;
    if (field.defense_shape == DefenseAreaShape::Stadium) {
        // Distance to the stadium's segment on the goal line; push radially.
        const double cy = std::clamp(y, -0.5 * field.defense_stretch_m, 0.5 * field.defense_stretch_m);
        const Eigen::Vector2d rel(std::max(depth, 0.0), y - cy);
        const double r = field.defense_radius_m + d;
        if (rel.norm() >= r) {
            return p;
        }
        const Eigen::Vector2d dir = rel.norm() > 1e-9 ? rel.normalized() : Eigen::Vector2d(1.0, 0.0);
        const Eigen::Vector2d out(dir.x() * r, cy + dir.y() * r);
        return {s * (field.half_length_m() - out.x()), out.y()};
    }
    const double qx = std::clamp(depth, 0.0, dd);
    const double qy = std::clamp(y, -hw, hw);
    const Eigen::Vector2d rel(depth - qx, y - qy);
    const double dist = rel.norm();
    if (dist >= d) {
        return p;
    }
    Eigen::Vector2d out;
    if (dist > 1e-9) {
        const Eigen::Vector2d q(qx, qy);
        out = q + rel / dist * d;
    } else {
        // Inside the area: to the front face or a side face, whichever is nearer.
        const double to_front = dd - depth;
        const double to_side = hw - std::abs(y);
        if (to_front <= to_side) {
            out = {dd + d, y};
        } else {
            out = {depth, (y >= 0.0 ? 1.0 : -1.0) * (hw + d)};
        }
    }
    return {s * (field.half_length_m() - out.x()), out.y()};
}

} // namespace

double goal_line_x(Side side, const FieldGeometry &field) { return sign_of(side) * field.half_length_m(); }

Eigen::Vector2d closest_valid_free_kick_position(const Eigen::Vector2d &p, const FieldGeometry &field,
                                                 const Rules &rules)
{
    Eigen::Vector2d q = clamp_to_field(p, field, rules.free_kick_line_margin_m);
    for (int i = 0; i < 3; ++i) { // pushing out of one area can only meet the lines again
        q = push_out_of_defense(q, Side::Left, field, rules.free_kick_defense_margin_m);
        q = push_out_of_defense(q, Side::Right, field, rules.free_kick_defense_margin_m);
        q = clamp_to_field(q, field, rules.free_kick_line_margin_m);
    }
    return q;
}

Eigen::Vector2d throw_in_position(const Eigen::Vector2d &crossing, const FieldGeometry &field,
                                  const Rules &rules)
{
    const double y = (crossing.y() >= 0.0 ? 1.0 : -1.0) * (field.half_width_m() - rules.throw_in_offset_m);
    const double hx = field.half_length_m() - rules.throw_in_offset_m;
    const Eigen::Vector2d p(std::clamp(crossing.x(), -hx, hx), y);
    return closest_valid_free_kick_position(p, field, rules);
}

Eigen::Vector2d goal_kick_position(const Eigen::Vector2d &crossing, Side side, const FieldGeometry &field,
                                   const Rules &rules)
{
    const double x = sign_of(side) * (field.half_length_m() - rules.goal_kick_offset_m);
    const double y =
        (crossing.y() >= 0.0 ? 1.0 : -1.0) * (field.half_width_m() - rules.free_kick_line_margin_m);
    return closest_valid_free_kick_position({x, y}, field, rules);
}

Eigen::Vector2d corner_kick_position(const Eigen::Vector2d &crossing, Side side, const FieldGeometry &field,
                                     const Rules &rules)
{
    const double x = sign_of(side) * (field.half_length_m() - rules.corner_kick_offset_m);
    const double y = (crossing.y() >= 0.0 ? 1.0 : -1.0) * (field.half_width_m() - rules.corner_kick_offset_m);
    return closest_valid_free_kick_position({x, y}, field, rules);
}

bool robot_on_field(const Eigen::Vector2d &p, const FieldGeometry &field)
{
    return field.in_field(p, -field.robot_radius_m);
}

} // namespace skuba::referee

namespace skuba::referee {

double defense_area_depth_inside(const Eigen::Vector2d &p, Side side, const FieldGeometry &field)
{
    if (!field.in_defense_area(p, side)) {
        return -field.distance_to_defense_area(p, side);
    }
    const double s = side == Side::Left ? -1.0 : 1.0;
    const double depth = field.half_length_m() - s * p.x();
    if (field.defense_shape == DefenseAreaShape::Stadium) {
        const double cy = std::clamp(p.y(), -0.5 * field.defense_stretch_m, 0.5 * field.defense_stretch_m);
        return std::min(depth, field.defense_radius_m - std::hypot(std::max(depth, 0.0), p.y() - cy));
    }
    return std::min({depth, field.defense_depth_m - depth, 0.5 * field.defense_width_m - std::abs(p.y())});
}

double distance_to_segment(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b)
{
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    if (len2 < 1e-12) {
        return (p - a).norm();
    }
    const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
    return (p - (a + t * ab)).norm();
}

} // namespace skuba::referee
