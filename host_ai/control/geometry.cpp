#include "host_ai/control/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace skuba::ai {

using Eigen::Vector2d;

double distance_point_segment(const Vector2d &p, const Vector2d &a, const Vector2d &b)
{
    const Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return (a + t * ab - p).norm();
}

namespace {

constexpr double kWallGapM = 0.02; // robot edge to the field wall, at least

double cross(const Vector2d &a, const Vector2d &b) { return a.x() * b.y() - a.y() * b.x(); }

bool segments_intersect(const Vector2d &a0, const Vector2d &a1, const Vector2d &b0, const Vector2d &b1)
{
    const double d1 = cross(a1 - a0, b0 - a0);
    const double d2 = cross(a1 - a0, b1 - a0);
    const double d3 = cross(b1 - b0, a0 - b0);
    const double d4 = cross(b1 - b0, a1 - b0);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
}

bool point_in_box(const Vector2d &p, const Box &b)
{
    return p.x() >= b.min_m.x() && p.x() <= b.max_m.x() && p.y() >= b.min_m.y() && p.y() <= b.max_m.y();
}

} // namespace

double distance_segment_segment(const Vector2d &a0, const Vector2d &a1, const Vector2d &b0,
                                const Vector2d &b1)
{
    if (segments_intersect(a0, a1, b0, b1))
        return 0.0;
    return std::min({distance_point_segment(a0, b0, b1), distance_point_segment(a1, b0, b1),
                     distance_point_segment(b0, a0, a1), distance_point_segment(b1, a0, a1)});
}

double distance_point_box(const Vector2d &p, const Box &box)
{
    const double dx = std::max({box.min_m.x() - p.x(), 0.0, p.x() - box.max_m.x()});
    const double dy = std::max({box.min_m.y() - p.y(), 0.0, p.y() - box.max_m.y()});
    return std::hypot(dx, dy);
}

double distance_segment_box(const Vector2d &a, const Vector2d &b, const Box &box)
{
    if (point_in_box(a, box) || point_in_box(b, box))
        return 0.0;
    const Vector2d c[4] = {box.min_m, Vector2d(box.max_m.x(), box.min_m.y()), box.max_m,
                           Vector2d(box.min_m.x(), box.max_m.y())};
    double d = std::min(distance_point_box(a, box), distance_point_box(b, box));
    for (int i = 0; i < 4; ++i) {
        d = std::min(d, distance_segment_segment(a, b, c[i], c[(i + 1) % 4]));
    }
    return d;
}

ObstacleMap::ObstacleMap(const FieldGeometry &field, double clearance_m)
    : field_(field), clearance_(clearance_m)
{
    // Robot centres may use the run-off area up to a robot radius and a small gap from the wall.
    const double margin = field.boundary_width_m - field.robot_radius_m - kWallGapM;
    const double hx = field.half_length_m() + margin;
    const double hy = field.half_width_m() + margin;
    bounds_ = Box{Vector2d(-hx, -hy), Vector2d(hx, hy)};
}

void ObstacleMap::add_robot(const Vector2d &c) { add_circle(Circle{c, field_.robot_radius_m}); }
void ObstacleMap::add_ball(const Vector2d &c) { add_circle(Circle{c, field_.ball_radius_m}); }

void ObstacleMap::add_defense_areas(bool own, bool opponent)
{
    const double gx = 0.5 * field_.length_m;
    for (int side : {-1, 1}) {
        if ((side < 0 && !own) || (side > 0 && !opponent))
            continue;
        if (field_.defense_shape == DefenseAreaShape::Rectangle) {
            // Extends behind the goal line to the boundary so robots cannot slip round it.
            const double inner = gx - field_.defense_depth_m;
            const double outer = gx + field_.boundary_width_m + 1.0;
            const double hw = 0.5 * field_.defense_width_m;
            if (side > 0) {
                add_box(Box{Vector2d(inner, -hw), Vector2d(outer, hw)});
            } else {
                add_box(Box{Vector2d(-outer, -hw), Vector2d(-inner, hw)});
            }
        } else {
            const double hs = 0.5 * field_.defense_stretch_m;
            add_capsule(Capsule{Vector2d(side * gx, -hs), Vector2d(side * gx, hs), field_.defense_radius_m});
        }
    }
}

bool ObstacleMap::in_bounds(const Vector2d &p) const { return point_in_box(p, bounds_); }

double ObstacleMap::clearance_at(const Vector2d &p) const
{
    double d = 1e9;
    for (const Capsule &c : capsules_)
        d = std::min(d, distance_point_segment(p, c.a_m, c.b_m) - c.radius_m);
    for (const Box &b : boxes_)
        d = std::min(d, distance_point_box(p, b));
    return d - clearance_;
}

bool ObstacleMap::point_free(const Vector2d &p) const { return in_bounds(p) && clearance_at(p) >= 0.0; }

bool ObstacleMap::segment_free(const Vector2d &a, const Vector2d &b) const
{
    if (!in_bounds(a) || !in_bounds(b))
        return false; // the bounds are convex
    for (const Capsule &c : capsules_) {
        const double r = c.radius_m + clearance_;
        // Cheap reject: the segment's bounding box against the capsule's.
        if (std::max(a.x(), b.x()) < std::min(c.a_m.x(), c.b_m.x()) - r ||
            std::min(a.x(), b.x()) > std::max(c.a_m.x(), c.b_m.x()) + r ||
            std::max(a.y(), b.y()) < std::min(c.a_m.y(), c.b_m.y()) - r ||
            std::min(a.y(), b.y()) > std::max(c.a_m.y(), c.b_m.y()) + r) {
            continue;
        }
        if (c.a_m == c.b_m) {
            // Circle: squared distance from the centre to the segment, no square root.
            const Vector2d ab = b - a;
            const Vector2d ac = c.a_m - a;
            const double len2 = ab.squaredNorm();
            const double t = len2 > 0.0 ? std::clamp(ac.dot(ab) / len2, 0.0, 1.0) : 0.0;
            if ((ac - t * ab).squaredNorm() < r * r)
                return false;
        } else if (distance_segment_segment(a, b, c.a_m, c.b_m) < r) {
            return false;
        }
    }
    for (const Box &bx : boxes_) {
        if (distance_segment_box(a, b, bx) < clearance_)
            return false;
    }
    return true;
}

ObstacleMap ObstacleMap::without_obstacles_at(const Vector2d &p) const
{
    ObstacleMap m(field_, clearance_);
    for (const Capsule &c : capsules_) {
        if (distance_point_segment(p, c.a_m, c.b_m) >= c.radius_m + clearance_)
            m.capsules_.push_back(c);
    }
    for (const Box &b : boxes_) {
        if (distance_point_box(p, b) >= clearance_)
            m.boxes_.push_back(b);
    }
    return m;
}

} // namespace skuba::ai
