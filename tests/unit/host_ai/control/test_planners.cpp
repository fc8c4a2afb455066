#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "common/constants.hpp"
#include "host_ai/control/geometry.hpp"
#include "host_ai/control/planners.hpp"
#include "host_ai/control/scenario.hpp"

namespace skuba::ai {
namespace {

using Eigen::Vector2d;

// Independent collision check of a path against every obstacle with the robot radius:
// circles/capsules by closed-form point-segment distance of the obstacle axis sampled
// densely, boxes by sampling the segment every 1 mm.
double seg_point_dist(const Vector2d &p, const Vector2d &a, const Vector2d &b)
{
    const Vector2d ab = b - a;
    const double l2 = ab.squaredNorm();
    const double t = l2 > 0 ? std::min(1.0, std::max(0.0, (p - a).dot(ab) / l2)) : 0.0;
    return (a + t * ab - p).norm();
}

::testing::AssertionResult path_is_collision_free(const ObstacleMap &map, const std::vector<Vector2d> &path)
{
    const double cl = map.clearance_m();
    for (std::size_t i = 1; i < path.size(); ++i) {
        const Vector2d a = path[i - 1], b = path[i];
        for (const Capsule &c : map.capsules()) {
            const int n = c.a_m == c.b_m ? 1 : 200;
            for (int k = 0; k < n; ++k) {
                const Vector2d q = n == 1 ? c.a_m : Vector2d(c.a_m + (c.b_m - c.a_m) * (k / (n - 1.0)));
                if (seg_point_dist(q, a, b) < c.radius_m + cl - 1e-9) {
                    return ::testing::AssertionFailure() << "segment " << i << " hits a circle/capsule";
                }
            }
        }
        const int steps = static_cast<int>((b - a).norm() / 0.001) + 2;
        for (int k = 0; k <= steps; ++k) {
            const Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
            if (!map.in_bounds(p))
                return ::testing::AssertionFailure() << "segment " << i << " leaves the field";
            for (const Box &bx : map.boxes()) {
                const double dx = std::max({bx.min_m.x() - p.x(), 0.0, p.x() - bx.max_m.x()});
                const double dy = std::max({bx.min_m.y() - p.y(), 0.0, p.y() - bx.max_m.y()});
                if (std::hypot(dx, dy) < cl - 1e-9) {
                    return ::testing::AssertionFailure() << "segment " << i << " enters a defence area";
                }
            }
        }
    }
    return ::testing::AssertionSuccess();
}

FieldGeometry field_for(int i)
{
    FieldGeometry f;
    f.defense_shape = i % 3 == 0 ? DefenseAreaShape::Stadium : DefenseAreaShape::Rectangle;
    return f;
}

// Harder than a match: up to 40 scattered robots, or walls of robots with gaps (some
// narrower than the robot) across the field between start and goal.
RandomField hard_field(int i)
{
    const FieldGeometry f = field_for(i);
    const double cl = f.robot_radius_m + 0.02;
    if (i % 2 == 0)
        return make_random_field(1000 + i, 10 + i % 31, f, cl);
    RandomField rf = make_random_field(1000 + i, 6, f, cl, 0.3, 0.0);
    Rng rng(static_cast<std::uint64_t>(5000 + i));
    const int walls = 1 + i % 3;
    for (int w = 0; w < walls; ++w) {
        const double x = -2.5 + 5.0 * (w + 0.5) / walls + rng.uniform(-0.3, 0.3);
        const double gap_y = rng.uniform(-2.5, 2.5);
        const double gap_w = rng.uniform(0.2, 0.8); // centre-to-centre free span
        for (double y = -3.2; y <= 3.2; y += 0.17) {
            if (std::abs(y - gap_y) < 0.5 * gap_w)
                continue;
            rf.robots_m.push_back({x, y});
            rf.map.add_robot({x, y});
        }
    }
    // Start and goal on opposite sides of the walls, free.
    for (int t = 0; t < 1000; ++t) {
        rf.start_m = Vector2d(rng.uniform(-4.5, -3.0), rng.uniform(-2.8, 2.8));
        if (rf.map.point_free(rf.start_m))
            break;
    }
    for (int t = 0; t < 1000; ++t) {
        rf.goal_m = Vector2d(rng.uniform(3.0, 4.5), rng.uniform(-2.8, 2.8));
        if (rf.map.point_free(rf.goal_m))
            break;
    }
    return rf;
}

TEST(Planners, ErrtFindsPathIn99PercentOfThousandFieldsWhereVisibilityGraphProvesOne)
{
    int provable = 0, errt_found = 0, subgoal_found = 0, direct_blocked = 0;
    VisibilityGraphConfig vcfg;
    vcfg.circle_vertices = 16;
    const VisibilityGraphPlanner vg(vcfg);
    const SubGoalPlanner sub;
    for (int i = 0; i < 1000; ++i) {
        SCOPED_TRACE(::testing::Message() << "field " << i);
        const RandomField rf = hard_field(i);
        if (!rf.map.point_free(rf.start_m) || !rf.map.point_free(rf.goal_m))
            continue;
        if (!rf.map.segment_free(rf.start_m, rf.goal_m))
            ++direct_blocked;
        ErrtConfig cfg;
        cfg.seed = static_cast<std::uint64_t>(i);
        ErrtPlanner errt(cfg);
        const PlanResult ref = vg.plan(rf.map, rf.start_m, rf.goal_m);
        const PlanResult e = errt.plan(rf.map, rf.start_m, rf.goal_m);
        const PlanResult s = sub.plan(rf.map, rf.start_m, rf.goal_m);
        if (ref.found()) {
            ++provable;
            ASSERT_TRUE(path_is_collision_free(rf.map, ref.waypoints_m));
            if (e.found())
                ++errt_found;
        }
        if (e.found()) {
            ASSERT_TRUE(path_is_collision_free(rf.map, e.waypoints_m));
            EXPECT_EQ(e.waypoints_m.front(), rf.start_m);
            EXPECT_EQ(e.waypoints_m.back(), rf.goal_m);
        }
        if (s.found()) {
            ++subgoal_found;
            ASSERT_TRUE(path_is_collision_free(rf.map, s.waypoints_m));
            EXPECT_EQ(s.waypoints_m.back(), rf.goal_m);
        }
    }
    std::printf("%d fields with the straight line blocked; visibility graph: %d paths; ERRT "
                "found %d of them; sub-goal found %d paths\n",
                direct_blocked, provable, errt_found, subgoal_found);
    EXPECT_GE(direct_blocked, 500);
    EXPECT_GE(provable, 500);
    EXPECT_GE(errt_found * 100, provable * 99);
}

TEST(Planners, ErrtSameSeedGivesSamePath)
{
    const FieldGeometry f;
    const RandomField rf = make_random_field(77, 14, f, 0.11);
    ErrtConfig cfg;
    cfg.seed = 5;
    ErrtPlanner a(cfg), b(cfg);
    for (int k = 0; k < 3; ++k) { // also through the waypoint cache
        const PlanResult pa = a.plan(rf.map, rf.start_m, rf.goal_m);
        const PlanResult pb = b.plan(rf.map, rf.start_m, rf.goal_m);
        ASSERT_EQ(pa.waypoints_m.size(), pb.waypoints_m.size());
        for (std::size_t i = 0; i < pa.waypoints_m.size(); ++i) {
            EXPECT_EQ(pa.waypoints_m[i], pb.waypoints_m[i]);
        }
    }
}

TEST(Planners, ErrtWaypointCacheHoldsPastWaypointsUpToCacheSize)
{
    const FieldGeometry f;
    ErrtConfig cfg;
    cfg.cache_size = 5;
    ErrtPlanner p(cfg);
    // A wall of robots across the field forces a detour (tree paths with waypoints).
    ObstacleMap map(f, 0.11);
    for (double y = -2.4; y <= 2.41; y += 0.16)
        map.add_robot({0.0, y});
    for (int k = 0; k < 10; ++k) {
        const PlanResult r = p.plan(map, {-2.0, 0.0}, {2.0, 0.3 * k - 1.0});
        ASSERT_TRUE(r.found());
        EXPECT_TRUE(path_is_collision_free(map, r.waypoints_m));
    }
    EXPECT_EQ(p.cache().size(), 5u);
}

TEST(Planners, GoalInsideObstacleIsReportedAsGoalBlocked)
{
    const FieldGeometry f;
    ObstacleMap map(f, 0.11);
    map.add_robot({1.0, 1.0});
    map.add_defense_areas(true, true);
    ErrtPlanner errt;
    EXPECT_EQ(errt.plan(map, {0, 0}, {1.05, 1.0}).status, PlanStatus::GoalBlocked);
    EXPECT_EQ(SubGoalPlanner().plan(map, {0, 0}, {4.2, 0.0}).status, PlanStatus::GoalBlocked);
    EXPECT_EQ(VisibilityGraphPlanner().plan(map, {0, 0}, {-4.2, 0.0}).status, PlanStatus::GoalBlocked);
}

TEST(Planners, StartTouchingARobotMayLeaveIt)
{
    const FieldGeometry f;
    ObstacleMap map(f, 0.11);
    map.add_robot({0.1, 0.0});
    map.add_robot({1.5, 0.0});
    ErrtPlanner errt;
    const PlanResult r = errt.plan(map, {0.0, 0.0}, {3.0, 0.0});
    ASSERT_TRUE(r.found());
    EXPECT_TRUE(r.start_in_collision);
    // Apart from the ignored robot the path is free.
    ObstacleMap rest(f, 0.11);
    rest.add_robot({1.5, 0.0});
    EXPECT_TRUE(path_is_collision_free(rest, r.waypoints_m));
}

TEST(Planners, StadiumDefenceAreaIsAvoidedWithRobotRadius)
{
    FieldGeometry f;
    f.defense_shape = DefenseAreaShape::Stadium;
    ObstacleMap map(f, f.robot_radius_m);
    map.add_defense_areas(false, true);
    // From one side of the opponent defence area to the other, along the goal line.
    const Vector2d s(4.0, -1.4), g(4.0, 1.4);
    EXPECT_FALSE(map.segment_free(s, g));
    for (const PlanResult &r : {ErrtPlanner().plan(map, s, g), SubGoalPlanner().plan(map, s, g),
                                VisibilityGraphPlanner().plan(map, s, g)}) {
        ASSERT_TRUE(r.found());
        EXPECT_TRUE(path_is_collision_free(map, r.waypoints_m));
    }
}

TEST(Planners, SubGoalIsStraightLineWhenClearAndGoesBesideOneBlockingRobot)
{
    const FieldGeometry f;
    ObstacleMap map(f, 0.11);
    const SubGoalPlanner sub;
    const PlanResult clear = sub.plan(map, {-2, 0}, {2, 0});
    ASSERT_TRUE(clear.found());
    EXPECT_EQ(clear.waypoints_m.size(), 2u);
    map.add_robot({0.0, 0.0});
    const PlanResult around = sub.plan(map, {-2, 0}, {2, 0});
    ASSERT_TRUE(around.found());
    EXPECT_EQ(around.waypoints_m.size(), 3u);
    EXPECT_TRUE(path_is_collision_free(map, around.waypoints_m));
    EXPECT_LT(around.length_m(), 4.1);
}

TEST(Planners, SubGoalRespectsDepthBound)
{
    const FieldGeometry f;
    ObstacleMap map(f, 0.11);
    map.add_robot({0.0, 0.0});
    SubGoalConfig cfg;
    cfg.max_depth = 0;
    EXPECT_EQ(SubGoalPlanner(cfg).plan(map, {-2, 0}, {2, 0}).status, PlanStatus::NoPath);
}

TEST(Planners, VisibilityGraphAroundOneCircleIsWithinOnePercentOfTangentArcLength)
{
    const FieldGeometry f;
    ObstacleMap map(f, 0.11);
    map.add_robot({0.0, 0.0}); // inflated radius 0.2 m
    const double R = 0.2, d = 2.0;
    // Tangent-arc-tangent around a circle centred between the ends, at distance d each.
    const double tangent = std::sqrt(d * d - R * R);
    const double arc = R * (kPi - 2.0 * std::acos(R / d));
    VisibilityGraphConfig cfg;
    cfg.circle_vertices = 32;
    const PlanResult r = VisibilityGraphPlanner(cfg).plan(map, {-d, 0}, {d, 0});
    ASSERT_TRUE(r.found());
    EXPECT_NEAR(r.length_m(), 2 * tangent + arc, 0.01 * (2 * tangent + arc));
    EXPECT_GE(r.length_m(), 2 * tangent + arc - 1e-9);
}

TEST(Planners, SmoothingNeverLengthensAndKeepsPathFree)
{
    const FieldGeometry f;
    for (int i = 0; i < 50; ++i) {
        const RandomField rf = make_random_field(500 + i, 16, f, 0.11);
        ErrtConfig cfg;
        cfg.refine_passes = 0;
        cfg.seed = static_cast<std::uint64_t>(i);
        ErrtPlanner errt(cfg);
        const PlanResult r = errt.plan(rf.map, rf.start_m, rf.goal_m);
        if (!r.found())
            continue;
        const auto smooth = smooth_path(rf.map, r.waypoints_m, 5);
        EXPECT_LE(path_length_m(smooth), r.length_m() + 1e-9);
        EXPECT_TRUE(path_is_collision_free(rf.map, smooth));
    }
}

TEST(Planners, SegmentBoxDistanceIsZeroWhenCrossingAndExactBeside)
{
    const Box b{{0, 0}, {1, 1}};
    EXPECT_EQ(distance_segment_box({-1, 0.5}, {2, 0.5}, b), 0.0);
    EXPECT_NEAR(distance_segment_box({-1, 1.5}, {2, 1.5}, b), 0.5, 1e-12);
    EXPECT_NEAR(distance_segment_box({2, 2}, {3, 3}, b), std::sqrt(2.0), 1e-12);
    EXPECT_NEAR(distance_segment_segment({0, 0}, {1, 0}, {0.5, 0.3}, {0.5, 2}), 0.3, 1e-12);
}

} // namespace
} // namespace skuba::ai
