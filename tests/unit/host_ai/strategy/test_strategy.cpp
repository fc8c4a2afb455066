#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "common/constants.hpp"
#include "host_ai/strategy/strategy.hpp"

namespace skuba::ai {
namespace {

StrategyInput six_robots(Play play, bool ours = true)
{
    StrategyInput in;
    const Eigen::Vector2d spots[6] = {{-4.2, 0.0}, {-1.0, 0.5}, {-2.0, -1.0},
                                      {0.5, 1.5},  {-3.0, 1.0}, {1.0, -2.0}};
    for (int i = 0; i < 6; ++i) {
        in.own.push_back(RobotView{i, spots[i], 0.0, {0.0, 0.0}, false});
    }
    in.ball_m = {0.0, 0.0};
    in.game.play = play;
    in.game.ours = ours;
    in.game.goalie_id = 0;
    return in;
}

std::map<Role, int> count_roles(const std::vector<RobotTask> &tasks)
{
    std::map<Role, int> n;
    for (const auto &t : tasks) {
        ++n[t.role];
    }
    return n;
}

TEST(Strategy, SixRobotsGetOneGoalieOneAttackerAndDefendersAndSupporters)
{
    StrategyModule s;
    const auto tasks = s.step(six_robots(Play::Running));
    ASSERT_EQ(tasks.size(), 6u);
    auto n = count_roles(tasks);
    EXPECT_EQ(n[Role::Goalie], 1);
    EXPECT_EQ(n[Role::Attacker], 1);
    EXPECT_EQ(n[Role::Defender], 2);
    EXPECT_EQ(n[Role::SupportAttacker], 2);
    EXPECT_EQ(tasks[0].role, Role::Goalie);   // the referee's goalie id
    EXPECT_EQ(tasks[1].role, Role::Attacker); // nearest to the ball (1.1 m)
}

TEST(Strategy, AttackerRoleDoesNotFlapBetweenTwoRobotsAtNearlyEqualDistance)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::Running);
    in.own[1].pos_m = {-1.0, 0.0}; // 1.00 m from the ball
    in.own[3].pos_m = {1.05, 0.0}; // 1.05 m
    EXPECT_EQ(s.step(in)[1].role, Role::Attacker);
    in.own[3].pos_m = {0.95, 0.0}; // now 5 cm closer: within the hysteresis
    EXPECT_EQ(s.step(in)[1].role, Role::Attacker);
    in.own[3].pos_m = {0.5, 0.0}; // half the distance: hand over
    EXPECT_EQ(s.step(in)[3].role, Role::Attacker);
}

TEST(Strategy, HaltStopsEveryRobot)
{
    StrategyModule s;
    for (const auto &t : s.step(six_robots(Play::Halt))) {
        EXPECT_TRUE(t.stop);
    }
}

TEST(Strategy, StopKeepsEveryTargetAtLeastHalfAMetreFromTheBallBelow1p5MetresPerSecond)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::Stop);
    in.ball_m = {-0.9, 0.4}; // next to robot 1
    for (const auto &t : s.step(in)) {
        EXPECT_GE((t.target_m - in.ball_m).norm(), 0.5) << role_name(t.role);
        EXPECT_LE(t.max_speed_m_s, 1.5);
        EXPECT_EQ(t.kick, KickKind::None);
    }
}

TEST(Strategy, KickoffPositionsAreInOwnHalfAndOutsideTheCentreCircleExceptOurKicker)
{
    for (const bool ours : {true, false}) {
        StrategyModule s;
        const auto tasks = s.step(six_robots(Play::KickoffPrepare, ours));
        for (const auto &t : tasks) {
            EXPECT_LT(t.target_m.x(), 0.0) << role_name(t.role);
            const bool kicker = ours && t.role == Role::Attacker;
            if (!kicker) {
                EXPECT_GE(t.target_m.norm(), 0.5 + 0.09) << role_name(t.role) << " ours=" << ours;
            } else {
                EXPECT_LT(t.target_m.norm(), 0.5);
            }
            EXPECT_EQ(t.kick, KickKind::None);
        }
    }
}

TEST(Strategy, OurKickoffKickerKicksAfterNormalStartOthersHoldPositions)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::Kickoff, true);
    in.own[1].pos_m = {-0.2, 0.0}; // lined up behind the ball, facing +x
    const auto tasks = s.step(in);
    EXPECT_EQ(tasks[1].role, Role::Attacker);
    EXPECT_NE(tasks[1].kick, KickKind::None);
    for (size_t i = 2; i < tasks.size(); ++i) {
        EXPECT_EQ(tasks[i].kick, KickKind::None);
    }
}

TEST(Strategy, ShotAimsAtTheOpenSideOfTheGoal)
{
    FieldGeometry f;
    // Their goalie covers the upper half of the goal mouth (goal at x = 4.5, |y| <= 0.5).
    std::vector<RobotView> opp = {RobotView{0, {4.3, 0.2}, 0.0, {0.0, 0.0}, false}};
    const auto shot = best_shot(f, Eigen::Vector2d(2.5, 0.0), opp);
    ASSERT_TRUE(shot.has_value());
    EXPECT_LT(shot->point_m.y(), -0.1);
    EXPECT_DOUBLE_EQ(shot->point_m.x(), 4.5);
    EXPECT_GT(shot->open_angle_rad, 0.05);
    // A wall of three robots closes the goal.
    opp = {RobotView{0, {4.3, 0.0}, 0, {0, 0}, false}, RobotView{1, {4.3, 0.22}, 0, {0, 0}, false},
           RobotView{2, {4.3, -0.22}, 0, {0, 0}, false}, RobotView{3, {4.3, 0.42}, 0, {0, 0}, false},
           RobotView{4, {4.3, -0.42}, 0, {0, 0}, false}};
    EXPECT_FALSE(best_shot(f, Eigen::Vector2d(2.5, 0.0), opp).has_value());
}

TEST(Strategy, AttackerPassesToAnOpenSupporterWhenTheGoalIsClosed)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::Running);
    in.ball_m = {2.5, 0.0};
    in.own[1].pos_m = {2.25, 0.0}; // behind the ball, facing +x: lined up
    for (int k = 0; k < 5; ++k) {
        in.opponents.push_back(RobotView{k, {4.3, -0.44 + 0.22 * k}, kPi, {0.0, 0.0}, false});
    }
    auto tasks = s.step(in);
    ASSERT_EQ(tasks[1].role, Role::Attacker);
    EXPECT_EQ(tasks[1].note, "pass (get behind ball)");
    // Line up behind the ball towards the receiver, as the first task asked.
    const double aim = tasks[1].target_theta_rad;
    in.own[1].theta_rad = aim;
    in.own[1].pos_m = in.ball_m - 0.14 * Eigen::Vector2d(std::cos(aim), std::sin(aim));
    tasks = s.step(in);
    EXPECT_EQ(tasks[1].note, "pass");
    EXPECT_EQ(tasks[1].kick, KickKind::Flat);
    // Sized so that the ball still rolls at about 1.5 m/s at the receiver.
    EXPECT_GT(tasks[1].kick_speed_m_s, 1.5);
    EXPECT_LT(tasks[1].kick_speed_m_s, 4.0);
}

TEST(Strategy, AttackerGetsBehindTheBallBeforeDrivingOntoIt)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::Running);
    in.ball_m = {1.0, 0.0};
    in.own[1].pos_m = {1.5, 0.0}; // on the wrong side of the ball
    auto t = s.step(in)[1];
    EXPECT_EQ(t.kick, KickKind::None);
    EXPECT_LT(t.target_m.x(), in.ball_m.x()); // goes round to the near side
    in.own[1].pos_m = {0.8, 0.0};
    t = s.step(in)[1];
    EXPECT_EQ(t.kick, KickKind::Flat); // open goal: shoot
    EXPECT_FALSE(t.avoid_ball);
}

TEST(Strategy, GoalieStaysBetweenBallAndGoalCentreInsideTheGoalMouth)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::Running);
    in.ball_m = {-2.0, 2.0};
    const auto t = s.step(in)[0];
    EXPECT_EQ(t.role, Role::Goalie);
    EXPECT_GT(t.target_m.y(), 0.0);
    EXPECT_LE(t.target_m.y(), 0.5);
    EXPECT_LT(t.target_m.x(), -4.2);
    EXPECT_FALSE(t.avoid_defense_areas);
}

TEST(Strategy, GoalieInterceptsAShotWhereItCrossesTheGoalLine)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::Running);
    in.ball_m = {-2.0, 0.0};
    in.ball_vel_m_s = {-4.0, -0.8}; // crosses x = -4.36 at y = -0.47
    const auto t = s.step(in)[0];
    EXPECT_EQ(t.note, "intercept shot");
    EXPECT_NEAR(t.target_m.y(), -0.455, 0.01); // clamped to the goal mouth
}

TEST(Strategy, OnlyTheGoalieTargetsOurDefenceAreaAndNobodyTheirs)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::Running);
    in.ball_m = {-4.0, 0.3}; // deep in our defence area
    const FieldGeometry &f = s.config().field;
    for (const auto &t : s.step(in)) {
        if (t.role != Role::Goalie) {
            EXPECT_FALSE(f.in_defense_area(t.target_m, Side::Left)) << role_name(t.role);
        }
        EXPECT_FALSE(f.in_defense_area(t.target_m, Side::Right));
        EXPECT_TRUE(f.in_field(t.target_m));
    }
}

// In STOP the rule keeps robot edges 0.2 m from the opponent's defence area; every target
// keeps the robot's edge a margin beyond that, and the planner is told to as well.
TEST(Strategy, InStopEveryTargetKeepsTheRobotEdgeMoreThan0p2mFromTheirDefenceArea)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::Stop);
    in.ball_m = {3.3, 0.9}; // just outside their defence area
    const FieldGeometry &f = s.config().field;
    const RuleNumbers &r = s.config().rules;
    for (const auto &t : s.step(in)) {
        EXPECT_FALSE(f.in_defense_area(
            t.target_m, Side::Right, f.robot_radius_m + r.defense_area_distance_m + r.defense_area_margin_m))
            << t.note << " at " << t.target_m.transpose();
        EXPECT_TRUE(t.avoid_opponent_defense_area_extra || t.role == Role::Goalie) << t.note;
    }
}

TEST(Strategy, TheirFreeKickKeepsUsHalfAMetreAwayAndTheAttackerBlocksTheWayToGoal)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::FreeKick, false);
    in.ball_m = {-1.0, 0.5};
    for (const auto &t : s.step(in)) {
        if (t.role == Role::Attacker) {
            const RuleNumbers &r = s.config().rules;
            EXPECT_NEAR((t.target_m - in.ball_m).norm(), r.free_kick_distance_m + r.distance_margin_m, 1e-9);
            EXPECT_LT(t.target_m.x(), in.ball_m.x());
        }
        EXPECT_GE(t.ball_clearance_m, 0.5);
        EXPECT_EQ(t.kick, KickKind::None);
    }
}

TEST(Strategy, OurBallPlacementCarriesTheBallAndOthersKeepClear)
{
    StrategyModule s;
    StrategyInput in = six_robots(Play::BallPlacement, true);
    in.game.placement_target_m = {1.0, -1.0};
    in.ball_m = {-0.9, 0.5};
    auto tasks = s.step(in);
    EXPECT_EQ(tasks[1].role, Role::Attacker);
    EXPECT_EQ(tasks[1].note, "fetch ball for placement");
    // The placer goes to the target side of the ball, facing the ball (it pulls it).
    const Eigen::Vector2d u = (in.game.placement_target_m - in.ball_m).normalized();
    EXPECT_GT((tasks[1].target_m - in.ball_m).dot(u), 0.1);
    EXPECT_NEAR(std::cos(tasks[1].target_theta_rad - std::atan2(-u.y(), -u.x())), 1.0, 1e-9);
    in.own[1].has_ball = true;
    tasks = s.step(in);
    EXPECT_EQ(tasks[1].note, "pull ball to placement");
    EXPECT_GT(tasks[1].dribbler, 0.0);
    EXPECT_TRUE(tasks[1].straight_only); // the bar holds the ball along the robot's axis only
    // The robot's centre goes beyond the target by the holding distance: the ball at the target.
    EXPECT_LT((tasks[1].target_m - in.game.placement_target_m).norm(), 0.12);
    EXPECT_GT((tasks[1].target_m - in.game.placement_target_m).dot(u), 0.05);
    for (size_t i = 2; i < tasks.size(); ++i) {
        EXPECT_GE((tasks[i].target_m - in.game.placement_target_m).norm(), 0.5);
    }
}

TEST(Strategy, PenaltyPositionsPutTheOthersBehindTheBall)
{
    for (const bool ours : {true, false}) {
        StrategyModule s;
        StrategyInput in = six_robots(Play::PenaltyPrepare, ours);
        const double mark_x = ours ? 4.5 - 6.0 : -4.5 + 6.0;
        in.ball_m = {mark_x, 0.0};
        for (const auto &t : s.step(in)) {
            if (t.role == Role::Goalie || (ours && t.role == Role::Attacker)) {
                continue;
            }
            // Behind the ball, seen from the goal the kick goes at: at least 0.4 m.
            const double behind = ours ? mark_x - t.target_m.x() : t.target_m.x() - mark_x;
            EXPECT_GE(behind, 0.4) << "ours=" << ours;
        }
    }
}

// best_shot as it was written first: an atan2 and an asin per opponent, the intervals in
// vectors. The module's version skips the opponents outside the goal's cone by cross
// products and keeps the intervals on the stack; it must give the same shot, bit for bit.
std::optional<ShotTarget> reference_best_shot(const FieldGeometry &field, const Eigen::Vector2d &from,
                                              const std::vector<RobotView> &opponents)
{
    const double gx = field.length_m / 2.0;
    if (from.x() >= gx) {
        return std::nullopt;
    }
    const double post = field.goal_width_m / 2.0 - field.ball_radius_m;
    std::vector<std::pair<double, double>> open = {
        {std::atan2(-post - from.y(), gx - from.x()), std::atan2(post - from.y(), gx - from.x())}};
    const double block_r = field.robot_radius_m + field.ball_radius_m;
    for (const auto &o : opponents) {
        const Eigen::Vector2d d = o.pos_m - from;
        if (d.x() <= -block_r || d.norm() < 1e-6) {
            continue;
        }
        const double c = std::atan2(d.y(), d.x());
        const double half = std::asin(std::min(1.0, block_r / d.norm()));
        std::vector<std::pair<double, double>> next;
        for (const auto &[lo, hi] : open) {
            if (c + half <= lo || c - half >= hi) {
                next.emplace_back(lo, hi);
                continue;
            }
            if (c - half > lo) {
                next.emplace_back(lo, c - half);
            }
            if (c + half < hi) {
                next.emplace_back(c + half, hi);
            }
        }
        open = std::move(next);
    }
    const auto widest = std::max_element(open.begin(), open.end(), [](const auto &a, const auto &b) {
        return a.second - a.first < b.second - b.first;
    });
    if (widest == open.end() || widest->second <= widest->first) {
        return std::nullopt;
    }
    const double mid = 0.5 * (widest->first + widest->second);
    const double y = from.y() + std::tan(mid) * (gx - from.x());
    return ShotTarget{Eigen::Vector2d(gx, y), widest->second - widest->first};
}

TEST(Strategy, BestShotWithoutAnglesOutsideTheGoalConeIsBitIdenticalOn20000Scenes)
{
    FieldGeometry f;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> x(-4.6, 4.6), y(-3.1, 3.1), near(-0.4, 0.4);
    std::uniform_int_distribution<int> count(0, 11);
    int open = 0;
    for (int n = 0; n < 20000; ++n) {
        const Eigen::Vector2d from(x(rng), y(rng));
        std::vector<RobotView> opp;
        const int k = count(rng);
        for (int i = 0; i < k; ++i) {
            // Half anywhere, half near the shooter or near the goal's mouth (the cases at
            // the cone's edge and inside a robot's radius).
            Eigen::Vector2d p(x(rng), y(rng));
            if (i % 4 == 1) {
                p = from + Eigen::Vector2d(near(rng), near(rng));
            } else if (i % 4 == 2) {
                p = Eigen::Vector2d(4.3 + 0.5 * near(rng), 2.0 * near(rng));
            }
            opp.push_back(RobotView{i, p, 0.0, {0.0, 0.0}, false});
        }
        const auto a = best_shot(f, from, opp);
        const auto b = reference_best_shot(f, from, opp);
        ASSERT_EQ(a.has_value(), b.has_value()) << "scene " << n;
        if (a) {
            ++open;
            ASSERT_EQ(a->open_angle_rad, b->open_angle_rad) << "scene " << n;
            ASSERT_EQ(a->point_m.x(), b->point_m.x()) << "scene " << n;
            ASSERT_EQ(a->point_m.y(), b->point_m.y()) << "scene " << n;
        }
    }
    EXPECT_GT(open, 5000); // the scenes include open goals, not only closed ones
}

} // namespace
} // namespace skuba::ai
