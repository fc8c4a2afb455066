// Field geometry and obstacles for the planners. Units: metres, field frame (x towards
// the opponent goal, origin at the centre).
#pragma once

#include <optional>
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

// Every distance the strategy and the planner must agree on, in one place: the planner
// inflates obstacles by planner_clearance_m() and the strategy puts its targets at
// least target_clearance_m() away from what the planner avoids, so that no target the
// strategy chooses is "blocked" for the planner by a rounding of margins.
struct MotionMargins {
    double obstacle_gap_m = 0.02; // robot edge to any obstacle the planner avoids
    double target_gap_m = 0.03;   // a strategy target, beyond the planner's inflated obstacle
    double wall_gap_m = 0.02;     // robot edge to the field wall, at least

    // Robot centre to an obstacle's surface, as the planner keeps it.
    double planner_clearance_m(const FieldGeometry &f) const { return f.robot_radius_m + obstacle_gap_m; }
    // Robot centre to an obstacle's surface, as the strategy places targets.
    double target_clearance_m(const FieldGeometry &f) const { return planner_clearance_m(f) + target_gap_m; }
    // How far beyond the field lines a robot centre may go (the run-off area less the
    // robot and the wall gap).
    double runoff_m(const FieldGeometry &f) const
    {
        return f.boundary_width_m - f.robot_radius_m - wall_gap_m;
    }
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
    // Distances within this of an obstacle's inflated surface go through the exact test;
    // beyond it the rounding of the exact test (about 1e-15 m for field coordinates) cannot
    // change its answer, so the cheap tests answer alone.
    static constexpr double kSureM = 1e-9;
    struct CapsuleQuery;
    struct BoxQuery;

public:
    ObstacleMap(const FieldGeometry &field, double clearance_m,
                double wall_gap_m = MotionMargins{}.wall_gap_m);

    void add_robot(const Eigen::Vector2d &centre_m); // a circle of field.robot_radius_m
    void add_ball(const Eigen::Vector2d &centre_m);  // a circle of field.ball_radius_m
    void add_circle(const Circle &c) { add_capsule(Capsule{c.centre_m, c.centre_m, c.radius_m}); }
    void add_capsule(const Capsule &c);
    void add_box(const Box &b);
    // Both defence areas (own at -x, opponent at +x) in the configured shape; the
    // opponent's grown by opponent_extra_m (the rules' distance during stoppages).
    void add_defense_areas(bool own, bool opponent, double opponent_extra_m = 0.0);

    const FieldGeometry &field() const { return field_; }
    double clearance_m() const { return clearance_; }
    const std::vector<Capsule> &capsules() const { return capsules_; }
    const std::vector<Box> &boxes() const { return boxes_; }
    // The region robot centres may use.
    Box bounds() const { return bounds_; }
    // Where capsules()[i] (boxes()[i]) can matter: its bounding box grown by the clearance
    // and a margin beyond the rounding of the exact tests. A point or segment outside it is
    // farther than radius + clearance (the clearance) from the obstacle, also as computed.
    Box capsule_reach(std::size_t i) const
    {
        const CapsuleQuery &q = capsule_q_[i];
        return Box{Eigen::Vector2d(q.min_x - kSureM, q.min_y - kSureM),
                   Eigen::Vector2d(q.max_x + kSureM, q.max_y + kSureM)};
    }
    Box box_reach(std::size_t i) const
    {
        const BoxQuery &q = box_q_[i];
        return Box{Eigen::Vector2d(q.min_x, q.min_y), Eigen::Vector2d(q.max_x, q.max_y)};
    }

    bool in_bounds(const Eigen::Vector2d &p) const;
    bool point_free(const Eigen::Vector2d &p) const;
    // Every point of the segment is free (exact for circles, capsules and boxes).
    bool segment_free(const Eigen::Vector2d &a, const Eigen::Vector2d &b) const;
    // Smallest distance from p to any obstacle surface minus clearance (< 0: in collision).
    double clearance_at(const Eigen::Vector2d &p) const;
    // clearance_at(p) >= gap_m, exactly, stopping at the first obstacle nearer than that.
    bool clear_by(const Eigen::Vector2d &p, double gap_m) const;
    // Room for this many obstacles without reallocation (a map is built every frame).
    void reserve(std::size_t capsules, std::size_t boxes);
    // No obstacles (the field, clearance and bounds stay); the storage is kept, so that a
    // map rebuilt every frame in place does not allocate.
    void clear();
    // A copy in which the obstacles that contain p no longer do (used when a robot starts
    // in collision, e.g. touching another robot or inside the ball's clearance): circles
    // and capsules shrink to just short of p, so that the robot may leave but not cross
    // them; those p is inside of even without the clearance, and boxes, are dropped.
    ObstacleMap without_obstacles_at(const Eigen::Vector2d &p) const;
    // A copy in which circles and capsules that hold p by at most max_depth_m shrink to
    // just short of p (deeper ones, and boxes, stay as they are).
    ObstacleMap shrunk_around(const Eigen::Vector2d &p, double max_depth_m) const;
    // The same in place.
    void shrink_around(const Eigen::Vector2d &p, double max_depth_m);
    // The free point nearest to p (p itself when it is free): the exact projections of p
    // out of the obstacles that hold it (twice, for overlapping obstacles), and failing
    // those rings of growing radius around p; nullopt when nothing is free within
    // max_radius_m. Ties (within a centimetre) go to the point nearest to `towards` (e.g.
    // the robot), which also gives the way out of an obstacle whose centre is p.
    std::optional<Eigen::Vector2d>
    nearest_free_point(const Eigen::Vector2d &p, double max_radius_m = 3.0,
                       const std::optional<Eigen::Vector2d> &towards = std::nullopt) const;

private:
    // What the queries need of one obstacle, computed once when it is added: the
    // bounding box of its inflated shape (for the cheap rejects), and for the squared
    // distance tests of point_free the squares of the inflated radius a little larger and
    // a little smaller (by kSureM: a squared distance beyond them is free or blocked
    // whatever the rounding of the exact test; between them the exact test decides).
    struct CapsuleQuery {
        double min_x, max_x, min_y, max_y; // inflated bounding box (as segment_free tests it)
        double r;                          // radius + clearance
        double r2;                         // r * r
        double sure_free2, sure_blocked2;  // (r + kSureM)^2, (r - kSureM)^2 (geometry.cpp)
        bool circle;                       // a == b
    };
    struct BoxQuery {
        double min_x, max_x, min_y, max_y; // the box grown by the clearance and kSureM
    };
    static CapsuleQuery capsule_query(const Capsule &c, double clearance_m);
    BoxQuery box_query(const Box &b) const;
    void rebuild_queries();
    // Exactly the test clearance_at(p) >= 0 makes for one obstacle.
    bool capsule_holds(std::size_t i, const Eigen::Vector2d &p) const;
    bool box_holds(std::size_t i, const Eigen::Vector2d &p) const;

    FieldGeometry field_;
    double clearance_;
    double wall_gap_;
    Box bounds_;
    std::vector<Capsule> capsules_;
    std::vector<Box> boxes_;
    std::vector<CapsuleQuery> capsule_q_; // parallel to capsules_
    std::vector<BoxQuery> box_q_;         // parallel to boxes_
};

} // namespace skuba::ai
