// Field geometry and obstacles for the planners. Units: metres, field frame (x towards
// the opponent goal, origin at the centre).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "common/field_geometry.hpp"

namespace skuba::ai {

struct Circle {
    Eigen::Vector2d centre_m;
    double radius_m;
};

// Axis-aligned rectangle.
struct Box {
    Eigen::Vector2d min_m;
    Eigen::Vector2d max_m;
};

// Points within radius_m of the segment a-b (a circle when a == b).
struct Capsule {
    Eigen::Vector2d a_m;
    Eigen::Vector2d b_m;
    double radius_m;
};

// Distance helpers.
double distance_point_segment(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &b);
double distance_segment_segment(const Eigen::Vector2d &a0, const Eigen::Vector2d &a1,
                                const Eigen::Vector2d &b0, const Eigen::Vector2d &b1);
double distance_point_box(const Eigen::Vector2d &p, const Box &box);
double distance_segment_box(const Eigen::Vector2d &a, const Eigen::Vector2d &b, const Box &box);

// The obstacles one robot must avoid, with its own radius (`clearance_m`) added when
// checking: a robot centre is free when it is at least clearance_m away from every
// obstacle and inside the field boundary (shrunk by nothing: the boundary constrains the
// centre). Other robots are circles of their radius, the ball a circle of its radius.
class ObstacleMap {
public:
    ObstacleMap(const FieldGeometry &field, double clearance_m);

    void add_robot(const Eigen::Vector2d &centre_m); // a circle of field.robot_radius_m
    void add_ball(const Eigen::Vector2d &centre_m);  // a circle of field.ball_radius_m
    void add_circle(const Circle &c) { capsules_.push_back(Capsule{c.centre_m, c.centre_m, c.radius_m}); }
    void add_capsule(const Capsule &c) { capsules_.push_back(c); }
    void add_box(const Box &b) { boxes_.push_back(b); }
    // Both defence areas (own at -x, opponent at +x) in the configured shape.
    void add_defense_areas(bool own, bool opponent);

    const FieldGeometry &field() const { return field_; }
    double clearance_m() const { return clearance_; }
    const std::vector<Capsule> &capsules() const { return capsules_; }
    const std::vector<Box> &boxes() const { return boxes_; }
    // The region robot centres may use.
    Box bounds() const { return bounds_; }

    bool in_bounds(const Eigen::Vector2d &p) const;
    bool point_free(const Eigen::Vector2d &p) const;
    // Every point of the segment is free (exact for circles, capsules and boxes).
    bool segment_free(const Eigen::Vector2d &a, const Eigen::Vector2d &b) const;
    // Smallest distance from p to any obstacle surface minus clearance (< 0: in collision).
    double clearance_at(const Eigen::Vector2d &p) const;
    // A copy without the obstacles that contain p (used when a robot starts in collision,
    // e.g. touching another robot: it may then leave).
    ObstacleMap without_obstacles_at(const Eigen::Vector2d &p) const;

private:
    FieldGeometry field_;
    double clearance_;
    Box bounds_;
    std::vector<Capsule> capsules_;
    std::vector<Box> boxes_;
};

} // namespace skuba::ai
