#include "host_ai/control/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/constants.hpp"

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

// distance_segment_segment(a0, a1, b0, b1) < r, exactly: its minimum is below r when
// any of its terms is, so the terms are tried in turn.
bool segments_closer_than(const Vector2d &a0, const Vector2d &a1, const Vector2d &b0, const Vector2d &b1,
                          double r)
{
    if (segments_intersect(a0, a1, b0, b1))
        return 0.0 < r;
    return distance_point_segment(a0, b0, b1) < r || distance_point_segment(a1, b0, b1) < r ||
           distance_point_segment(b0, a0, a1) < r || distance_point_segment(b1, a0, a1) < r;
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

namespace {

// distance_segment_box(a, b, box) < r, exactly: each of the terms of its minimum is tried
// in turn, and an edge whose reach (its bounding box grown by r and a margin beyond
// rounding) the segment's bounding box misses is farther than r.
bool segment_box_closer_than(const Vector2d &a, const Vector2d &b, const Box &box, double r)
{
    if (point_in_box(a, box) || point_in_box(b, box))
        return 0.0 < r;
    if (distance_point_box(a, box) < r || distance_point_box(b, box) < r)
        return true;
    const Vector2d c[4] = {box.min_m, Vector2d(box.max_m.x(), box.min_m.y()), box.max_m,
                           Vector2d(box.min_m.x(), box.max_m.y())};
    const Vector2d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    const double g = r + 1e-9;
    for (int i = 0; i < 4; ++i) {
        const Vector2d &e0 = c[i], &e1 = c[(i + 1) % 4];
        if (hi.x() < std::min(e0.x(), e1.x()) - g || lo.x() > std::max(e0.x(), e1.x()) + g ||
            hi.y() < std::min(e0.y(), e1.y()) - g || lo.y() > std::max(e0.y(), e1.y()) + g)
            continue;
        if (segments_closer_than(a, b, e0, e1, r))
            return true;
    }
    return false;
}

} // namespace

ObstacleMap::ObstacleMap(const FieldGeometry &field, double clearance_m, double wall_gap_m)
    : field_(field), clearance_(clearance_m), wall_gap_(wall_gap_m)
{
    // Robot centres may use the run-off area up to a robot radius and a small gap from the wall.
    const double margin = field.boundary_width_m - field.robot_radius_m - wall_gap_m;
    const double hx = field.half_length_m() + margin;
    const double hy = field.half_width_m() + margin;
    bounds_ = Box{Vector2d(-hx, -hy), Vector2d(hx, hy)};
}

ObstacleMap::CapsuleQuery ObstacleMap::capsule_query(const Capsule &c, double clearance_m)
{
    CapsuleQuery q{};
    q.r = c.radius_m + clearance_m;
    q.min_x = std::min(c.a_m.x(), c.b_m.x()) - q.r;
    q.max_x = std::max(c.a_m.x(), c.b_m.x()) + q.r;
    q.min_y = std::min(c.a_m.y(), c.b_m.y()) - q.r;
    q.max_y = std::max(c.a_m.y(), c.b_m.y()) + q.r;
    q.r2 = q.r * q.r;
    q.circle = c.a_m == c.b_m;
    if (q.r > 2.0 * kSureM && std::isfinite(q.r)) {
        q.sure_free2 = (q.r + kSureM) * (q.r + kSureM);
        q.sure_blocked2 = (q.r - kSureM) * (q.r - kSureM);
    } else {
        // Nothing is sure: the exact test decides every point.
        q.sure_free2 = std::numeric_limits<double>::infinity();
        q.sure_blocked2 = -std::numeric_limits<double>::infinity();
    }
    return q;
}

ObstacleMap::BoxQuery ObstacleMap::box_query(const Box &b) const
{
    const double g = clearance_ + kSureM;
    return BoxQuery{b.min_m.x() - g, b.max_m.x() + g, b.min_m.y() - g, b.max_m.y() + g};
}

void ObstacleMap::add_capsule(const Capsule &c)
{
    capsules_.push_back(c);
    capsule_q_.push_back(capsule_query(c, clearance_));
}

void ObstacleMap::add_box(const Box &b)
{
    boxes_.push_back(b);
    box_q_.push_back(box_query(b));
}

void ObstacleMap::rebuild_queries()
{
    capsule_q_.clear();
    for (const Capsule &c : capsules_)
        capsule_q_.push_back(capsule_query(c, clearance_));
    box_q_.clear();
    for (const Box &b : boxes_)
        box_q_.push_back(box_query(b));
}

// Inline: point_free calls it for every obstacle of every point it tests.
inline bool ObstacleMap::capsule_holds(std::size_t i, const Vector2d &p) const
{
    const Capsule &c = capsules_[i];
    const CapsuleQuery &q = capsule_q_[i];
    // The squared distance as distance_point_segment computes the distance before its root
    // (for a circle its projection is the centre itself: the same vector).
    double d2;
    if (q.circle) {
        d2 = (c.a_m - p).squaredNorm();
    } else {
        const Vector2d ab = c.b_m - c.a_m;
        const double len2 = ab.squaredNorm();
        double t = len2 > 0.0 ? (p - c.a_m).dot(ab) / len2 : 0.0;
        t = std::clamp(t, 0.0, 1.0);
        d2 = (c.a_m + t * ab - p).squaredNorm();
    }
    if (d2 >= q.sure_free2)
        return false;
    if (d2 < q.sure_blocked2)
        return true;
    // clearance_at's arithmetic for this obstacle.
    return (std::sqrt(d2) - c.radius_m) - clearance_ < 0.0;
}

inline bool ObstacleMap::box_holds(std::size_t i, const Vector2d &p) const
{
    const BoxQuery &q = box_q_[i];
    if (p.x() < q.min_x || p.x() > q.max_x || p.y() < q.min_y || p.y() > q.max_y)
        return false;
    const Box &b = boxes_[i];
    const double dx = std::max({b.min_m.x() - p.x(), 0.0, p.x() - b.max_m.x()});
    const double dy = std::max({b.min_m.y() - p.y(), 0.0, p.y() - b.max_m.y()});
    // hypot(x, 0) is |x| exactly.
    const double d = dx == 0.0 ? dy : dy == 0.0 ? dx : std::hypot(dx, dy);
    return d - clearance_ < 0.0;
}

void ObstacleMap::add_robot(const Vector2d &c) { add_circle(Circle{c, field_.robot_radius_m}); }
void ObstacleMap::add_ball(const Vector2d &c) { add_circle(Circle{c, field_.ball_radius_m}); }

void ObstacleMap::add_defense_areas(bool own, bool opponent, double opponent_extra_m)
{
    const double gx = 0.5 * field_.length_m;
    for (int side : {-1, 1}) {
        if ((side < 0 && !own) || (side > 0 && !opponent))
            continue;
        const double extra = side > 0 ? std::max(0.0, opponent_extra_m) : 0.0;
        if (field_.defense_shape == DefenseAreaShape::Rectangle) {
            // Extends behind the goal line to the boundary so robots cannot slip round it.
            const double inner = gx - field_.defense_depth_m - extra;
            const double outer = gx + field_.boundary_width_m + 1.0;
            const double hw = 0.5 * field_.defense_width_m + extra;
            if (side > 0) {
                add_box(Box{Vector2d(inner, -hw), Vector2d(outer, hw)});
            } else {
                add_box(Box{Vector2d(-outer, -hw), Vector2d(-inner, hw)});
            }
        } else {
            const double hs = 0.5 * field_.defense_stretch_m;
            add_capsule(
                Capsule{Vector2d(side * gx, -hs), Vector2d(side * gx, hs), field_.defense_radius_m + extra});
        }
    }
}

bool ObstacleMap::in_bounds(const Vector2d &p) const { return point_in_box(p, bounds_); }

double ObstacleMap::clearance_at(const Vector2d &p) const
{
    double d = 1e9;
    for (std::size_t i = 0; i < capsules_.size(); ++i) {
        const Capsule &c = capsules_[i];
        // A circle's projection is its centre: the same vector distance_point_segment forms.
        const double dist =
            capsule_q_[i].circle ? (c.a_m - p).norm() : distance_point_segment(p, c.a_m, c.b_m);
        d = std::min(d, dist - c.radius_m);
    }
    for (const Box &b : boxes_)
        d = std::min(d, distance_point_box(p, b));
    return d - clearance_;
}

bool ObstacleMap::clear_by(const Vector2d &p, double gap_m) const
{
    // As point_free below, with the obstacles grown by gap_m (no sure cases: the gap
    // varies, and this runs a few times per frame).
    if (!(1e9 - clearance_ >= gap_m))
        return false;
    for (std::size_t i = 0; i < capsules_.size(); ++i) {
        const Capsule &c = capsules_[i];
        const CapsuleQuery &q = capsule_q_[i];
        if (p.x() < q.min_x - gap_m - kSureM || p.x() > q.max_x + gap_m + kSureM ||
            p.y() < q.min_y - gap_m - kSureM || p.y() > q.max_y + gap_m + kSureM)
            continue; // farther than radius + clearance + gap
        const double dist = q.circle ? (c.a_m - p).norm() : distance_point_segment(p, c.a_m, c.b_m);
        if ((dist - c.radius_m) - clearance_ < gap_m)
            return false; // (a NaN, which clearance_at's min skips, is skipped too)
    }
    for (const Box &b : boxes_) {
        if (distance_point_box(p, b) - clearance_ < gap_m)
            return false;
    }
    return true;
}

void ObstacleMap::reserve(std::size_t capsules, std::size_t boxes)
{
    capsules_.reserve(capsules);
    capsule_q_.reserve(capsules);
    boxes_.reserve(boxes);
    box_q_.reserve(boxes);
}

void ObstacleMap::clear()
{
    capsules_.clear();
    capsule_q_.clear();
    boxes_.clear();
    box_q_.clear();
}

// clearance_at(p) >= 0 is min_i(v_i) - clearance >= 0 over the obstacles' values v_i, and
// rounding is monotonic, so it holds exactly when v_i - clearance >= 0 for every i: the
// obstacles are tested one by one (each exactly as clearance_at would, after the sure
// cases) and the first that holds p answers.
bool ObstacleMap::point_free(const Vector2d &p) const
{
    if (!in_bounds(p))
        return false;
    for (std::size_t i = 0; i < capsules_.size(); ++i) {
        if (capsule_holds(i, p))
            return false;
    }
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
        if (box_holds(i, p))
            return false;
    }
    return true;
}

bool ObstacleMap::segment_free(const Vector2d &a, const Vector2d &b) const
{
    if (!in_bounds(a) || !in_bounds(b))
        return false; // the bounds are convex
    const double lo_x = std::min(a.x(), b.x()), hi_x = std::max(a.x(), b.x());
    const double lo_y = std::min(a.y(), b.y()), hi_y = std::max(a.y(), b.y());
    for (std::size_t i = 0; i < capsules_.size(); ++i) {
        const CapsuleQuery &q = capsule_q_[i];
        // Cheap reject: the segment's bounding box against the capsule's.
        if (hi_x < q.min_x || lo_x > q.max_x || hi_y < q.min_y || lo_y > q.max_y)
            continue;
        const Capsule &c = capsules_[i];
        if (q.circle) {
            // Circle: squared distance from the centre to the segment, no square root.
            const Vector2d ab = b - a;
            const Vector2d ac = c.a_m - a;
            const double len2 = ab.squaredNorm();
            const double t = len2 > 0.0 ? std::clamp(ac.dot(ab) / len2, 0.0, 1.0) : 0.0;
            if ((ac - t * ab).squaredNorm() < q.r2)
                return false;
        } else if (segments_closer_than(a, b, c.a_m, c.b_m, q.r)) {
            return false;
        }
    }
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
        // A segment whose bounding box keeps more than the clearance from the box (on one
        // axis) is farther than that from every point of it.
        const BoxQuery &q = box_q_[i];
        if (hi_x < q.min_x || lo_x > q.max_x || hi_y < q.min_y || lo_y > q.max_y)
            continue;
        if (segment_box_closer_than(a, b, boxes_[i], clearance_))
            return false;
    }
    return true;
}

ObstacleMap ObstacleMap::without_obstacles_at(const Vector2d &p) const
{
    ObstacleMap m(field_, clearance_, wall_gap_);
    constexpr double kInside = 1e-3; // the start lies this far outside a shrunk obstacle
    for (const Capsule &c : capsules_) {
        const double d = distance_point_segment(p, c.a_m, c.b_m);
        if (d >= c.radius_m + clearance_) {
            m.capsules_.push_back(c);
        } else if (d - clearance_ - kInside > 0.0) {
            // Shrunk to just short of the start: the robot may leave, not cross it.
            m.capsules_.push_back(Capsule{c.a_m, c.b_m, d - clearance_ - kInside});
        }
    }
    for (const Box &b : boxes_) {
        if (distance_point_box(p, b) >= clearance_)
            m.boxes_.push_back(b);
    }
    m.rebuild_queries();
    return m;
}

ObstacleMap ObstacleMap::shrunk_around(const Vector2d &p, double max_depth_m) const
{
    ObstacleMap m = *this;
    m.shrink_around(p, max_depth_m);
    return m;
}

void ObstacleMap::shrink_around(const Vector2d &p, double max_depth_m)
{
    constexpr double kInside = 1e-3;
    for (Capsule &c : capsules_) {
        const double d = distance_point_segment(p, c.a_m, c.b_m);
        const double depth = c.radius_m + clearance_ - d;
        if (depth > 0.0 && depth <= max_depth_m)
            c.radius_m = std::max(0.0, d - clearance_ - kInside);
    }
    rebuild_queries();
}

std::optional<Vector2d> ObstacleMap::nearest_free_point(const Vector2d &p, double max_radius_m,
                                                        const std::optional<Vector2d> &towards) const
{
    if (point_free(p))
        return p;
    constexpr double kOut = 1e-4; // just beyond the surface
    const Vector2d q = p.cwiseMax(bounds_.min_m + Vector2d::Constant(kOut))
                           .cwiseMin(bounds_.max_m - Vector2d::Constant(kOut));
    // Exact projections out of each obstacle holding a point.
    auto projections = [&](const Vector2d &x, std::vector<Vector2d> &out) {
        out.push_back(x);
        for (const Capsule &c : capsules_) {
            const Vector2d ab = c.b_m - c.a_m;
            const double len2 = ab.squaredNorm();
            const double t = len2 > 0.0 ? std::clamp((x - c.a_m).dot(ab) / len2, 0.0, 1.0) : 0.0;
            const Vector2d on = c.a_m + t * ab;
            const double r = c.radius_m + clearance_ + kOut;
            Vector2d d = x - on;
            if (d.norm() >= r)
                continue;
            if (d.norm() < 1e-9) {
                d = towards && (*towards - on).norm() > 1e-9 ? Vector2d(*towards - on)
                    : len2 > 0.0                             ? Vector2d(-ab.y(), ab.x())
                                                             : Vector2d(-on.x(), -on.y());
                if (d.norm() < 1e-9)
                    d = Vector2d(-1.0, 0.0);
            }
            out.push_back(on + d.normalized() * r);
        }
        for (const Box &b : boxes_) {
            const double r = clearance_ + kOut;
            if (distance_point_box(x, b) >= r)
                continue;
            out.emplace_back(b.min_m.x() - r, x.y());
            out.emplace_back(b.max_m.x() + r, x.y());
            out.emplace_back(x.x(), b.min_m.y() - r);
            out.emplace_back(x.x(), b.max_m.y() + r);
        }
    };
    std::vector<Vector2d> first, second;
    projections(q, first);
    for (const Vector2d &c : first)
        projections(c, second);
    std::optional<Vector2d> best;
    double best_d = max_radius_m;
    constexpr double kTie = 0.01;
    auto better = [&](const Vector2d &c, double d) {
        if (!best || d < best_d - kTie)
            return true;
        if (d > best_d + kTie || !towards)
            return d < best_d;
        return (c - *towards).norm() < (*best - *towards).norm();
    };
    for (const Vector2d &c : second) {
        const double d = (c - p).norm();
        if (d <= max_radius_m && point_free(c) && better(c, d)) {
            best_d = best ? std::min(best_d, d) : d;
            best = c;
        }
    }
    // Rings around p, 1 cm apart, while they can still beat the best projection. A ring
    // that lies inside one obstacle (with kSureM to spare) holds no free point and is
    // skipped: its points are at most r from p.
    constexpr double kRingStep = 0.01;
    constexpr int kAngles = 64;
    struct Directions {
        double c[kAngles], s[kAngles];
        Directions()
        {
            for (int k = 0; k < kAngles; ++k) {
                const double a = kTwoPi * k / kAngles;
                c[k] = std::cos(a);
                s[k] = std::sin(a);
            }
        }
    };
    static const Directions dirs;
    double inside_r = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < capsules_.size(); ++i) {
        const Capsule &c = capsules_[i];
        inside_r = std::max(inside_r, capsule_q_[i].r - kSureM - distance_point_segment(p, c.a_m, c.b_m));
    }
    for (const Box &b : boxes_)
        inside_r = std::max(inside_r, clearance_ - kSureM - distance_point_box(p, b));
    for (double r = kRingStep; r < best_d - kTie; r += kRingStep) {
        if (r < inside_r)
            continue;
        std::optional<Vector2d> ring;
        for (int k = 0; k < kAngles; ++k) {
            const Vector2d c = p + r * Vector2d(dirs.c[k], dirs.s[k]);
            if ((!ring || (towards && (c - *towards).norm() < (*ring - *towards).norm())) && point_free(c)) {
                ring = c;
            }
        }
        if (ring) {
            return ring;
        }
    }
    return best;
}

} // namespace skuba::ai
