// Each skill's geometry with physical expectations (host_ai/strategy/skills.hpp) and the
// strategy's use of them.
#include <gtest/gtest.h>

#include <cmath>

#include "common/constants.hpp"
#include "host_ai/strategy/simple_policy.hpp"
#include "host_ai/strategy/skills.hpp"
#include "host_ai/strategy/strategy.hpp"

namespace skuba::ai {
namespace {

using Eigen::Vector2d;

TEST(Skills, FromRestARobotCovers1mAt2mps2In1s)
{
    EXPECT_NEAR(time_to_reach_s(1.0, 0.0, 3.0, 2.0), 1.0, 1e-12);
    // Capped at 2 m/s: 1 s to reach it (1 m), then 3 m at 2 m/s.
    EXPECT_NEAR(time_to_reach_s(4.0, 0.0, 2.0, 2.0), 2.5, 1e-12);
    // Moving away at 1 m/s: 0.5 s to stop (0.25 m further away), then 1.25 m from rest.
    EXPECT_NEAR(time_to_reach_s(1.0, -1.0, 3.0, 2.0), 0.5 + std::sqrt(1.25), 1e-12);
}

TEST(Skills, ARollingBallAt2mpsWith0p4mps2StopsAfter5mIn5s)
{
    const Vector2d v(2.0, 0.0);
    EXPECT_NEAR(ball_stop_time_s(v, 0.4), 5.0, 1e-12);
    EXPECT_NEAR(ball_position_at({0.0, 0.0}, v, 0.4, 1.0).x(), 2.0 - 0.2, 1e-12);
    EXPECT_NEAR(ball_position_at({0.0, 0.0}, v, 0.4, 100.0).x(), 5.0, 1e-12);
}

TEST(Skills, InterceptIsTheEarliestPointOfTheBallPathTheRobotReachesFirst)
{
    const Vector2d ball(0.0, 0.0), vel(3.0, 0.0), robot(2.0, 1.0);
    const double vmax = 2.4, amax = 2.5, reach = 0.09;
    const Intercept ic = earliest_intercept(ball, vel, 0.4, robot, Vector2d::Zero(), vmax, amax, reach);
    ASSERT_FALSE(ic.ball_stopped);
    // The ball is where its model puts it then, the robot just in front of it.
    EXPECT_NEAR((ic.ball_m - ball_position_at(ball, vel, 0.4, ic.t_s)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((ic.robot_m - ic.ball_m).norm(), reach, 1e-12);
    EXPECT_LE(time_to_reach_s((ic.robot_m - robot).norm(), 0.0, vmax, amax), ic.t_s);
    // 20 ms earlier the robot would be late.
    const double t = ic.t_s - 0.02;
    const Vector2d r = ball_position_at(ball, vel, 0.4, t) + Vector2d(reach, 0.0);
    EXPECT_GT(time_to_reach_s((r - robot).norm(), 0.0, vmax, amax), t);
}

TEST(Skills, AStillBallIsMetFromTheRobotsSide)
{
    const Intercept ic =
        earliest_intercept({1.0, 0.0}, Vector2d::Zero(), 0.4, {0.0, 0.0}, Vector2d::Zero(), 2.0, 2.0, 0.1);
    EXPECT_TRUE(ic.ball_stopped);
    EXPECT_NEAR(ic.robot_m.x(), 0.9, 1e-12);
}

TEST(Skills, AShotAt4mpsFrom3mCrossesTheGoalLineWhereItsStraightPathSays)
{
    // From (-1.5, 0) towards (-4.5, 0.3): 3.015 m; rolling at 0.4 m/s^2 it loses ~0.15 m/s.
    const Vector2d b(-1.5, 0.0);
    const Vector2d d = (Vector2d(-4.5, 0.3) - b).normalized();
    const auto c = crossing_x(b, 4.0 * d, 0.4, -4.5);
    ASSERT_TRUE(c);
    EXPECT_NEAR(c->y_m, 0.3, 1e-12);
    const double s = (Vector2d(-4.5, 0.3) - b).norm();
    EXPECT_NEAR(4.0 * c->t_s - 0.2 * c->t_s * c->t_s, s, 1e-9);
    // A slow ball stops before the line.
    EXPECT_FALSE(crossing_x(b, 1.0 * d, 0.4, -4.5));
}

TEST(Skills, AChipAt45DegreesClearsARobot0p5mAheadAndLandsBeforeTheTarget)
{
    const double a = kPi / 4.0, h = 0.15 + 0.0215;
    const auto v = chip_speed_m_s(0.41, 0.59, h, 2.0, a, 6.0);
    ASSERT_TRUE(v);
    EXPECT_LE(*v, 6.0);
    for (double x : {0.41, 0.5, 0.59}) {
        const double z =
            x * std::tan(a) - kGravity_m_s2 * x * x / (2.0 * *v * *v * std::cos(a) * std::cos(a));
        EXPECT_GE(z, h) << "x " << x;
    }
    EXPECT_LE(chip_carry_m(*v, a), 2.0);
    // A robot 0.1 m ahead cannot be cleared (the ball is not that high yet).
    EXPECT_FALSE(chip_speed_m_s(0.01, 0.19, h, 2.0, a, 6.0));
}

TEST(Skills, APassSpeedArrivesAt1p5mpsAfter3mAt0p4mps2)
{
    const double v = pass_speed_m_s(3.0, 1.5, 0.4, 6.5);
    EXPECT_NEAR(v * v - 2.0 * 0.4 * 3.0, 1.5 * 1.5, 1e-9);
}

TEST(Skills, BehindABallInTheCornerNoKickDirectionIsReachable)
{
    const FieldGeometry f;
    const MotionMargins m;
    // Against the wall in the corner (wall 0.3 m beyond the lines).
    EXPECT_FALSE(reachable_kick_direction(f, m, {4.7, 3.2}, {-1.0, -0.2}, 0.17, 1.2));
    // On the touch line: the straight direction along the line is fine.
    const auto d = reachable_kick_direction(f, m, {0.0, 3.0}, {1.0, 0.0}, 0.17, 1.2);
    ASSERT_TRUE(d);
    EXPECT_NEAR(d->x(), 1.0, 1e-12);
    // Inward from the corner: the diagonal.
    const Vector2d in = inward_direction(f, {4.6, 3.1});
    EXPECT_NEAR(in.x(), -std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(in.y(), -std::sqrt(0.5), 1e-12);
}

TEST(Skills, DefenceAreaExitOnTheGoalToBallRayLiesOnTheGrownFrontLine)
{
    const FieldGeometry f;
    const Vector2d p = defense_area_exit(f, f.goal_centre(Side::Left), {0.0, 0.0}, 0.14);
    EXPECT_NEAR(p.x(), -4.5 + 1.0 + 0.14, 1e-6);
    EXPECT_NEAR(p.y(), 0.0, 1e-9);
    const Vector2d q = push_out_of_defense_area(f, {-4.0, 0.9}, Side::Left, 0.14);
    EXPECT_NEAR(q.y(), 1.0 + 0.14, 1e-2);
    EXPECT_FALSE(f.in_defense_area(q, Side::Left, 0.14));
}

StrategyInput scene(Play play = Play::Running)
{
    StrategyInput in;
    const Vector2d spots[6] = {{-4.2, 0.0}, {-1.0, 0.5}, {-2.0, -1.0}, {0.5, 1.5}, {-3.0, 1.0}, {1.0, -2.0}};
    for (int i = 0; i < 6; ++i) {
        in.own.push_back(RobotView{i, spots[i], 0.0, {0.0, 0.0}, false});
    }
    in.game.play = play;
    in.game.goalie_id = 0;
    return in;
}

TEST(StrategySkills, APassRollingTowardsASupporterIsReceivedFacingTheBallWithTheDribblerOn)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.ball_m = {-0.5, -0.5};
    in.ball_vel_m_s = Vector2d(1.0, -1.0).normalized() * 2.5; // towards robot 5 at (1, -2)
    const auto tasks = s.step(in);
    EXPECT_EQ(tasks[5].role, Role::Attacker);
    EXPECT_EQ(tasks[5].note, "receive");
    EXPECT_DOUBLE_EQ(tasks[5].dribbler, 1.0);
    // Facing the ball: against its velocity.
    EXPECT_NEAR(std::abs(wrap_angle(tasks[5].target_theta_rad - std::atan2(1.0, -1.0))), 0.0, 1e-9);
}

TEST(StrategySkills, BlockedStraightLineAtGoalIsChippedOverTheRobot)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.own.resize(2); // goalie and attacker only: nobody to pass to
    in.ball_m = {2.0, 0.0};
    in.own[1].pos_m = {2.0 - 0.12, 0.0};
    in.own[1].has_ball = true;
    // A wall of opponents 0.6 m ahead closes every gap of the goal.
    for (double y = -0.6; y <= 0.61; y += 0.15) {
        in.opponents.push_back(
            RobotView{static_cast<int>(in.opponents.size()), {2.6, y}, kPi, {0.0, 0.0}, false});
    }
    const auto tasks = s.step(in);
    EXPECT_EQ(tasks[1].kick, KickKind::Chip);
    EXPECT_EQ(tasks[1].note, "chip at goal");
    EXPECT_LE(tasks[1].kick_speed_m_s, s.config().max_chip_speed_m_s);
}

TEST(StrategySkills, NoKickIsEverAskedFasterThanTheRules6p5mps)
{
    StrategyModule s;
    for (double x = -3.0; x <= 3.0; x += 1.0) {
        StrategyInput in = scene();
        in.ball_m = {x, 0.3};
        for (auto &r : in.own) {
            r.has_ball = true;
        }
        for (const auto &t : s.step(in)) {
            EXPECT_LE(t.kick_speed_m_s, 6.5);
        }
    }
}

TEST(StrategySkills, ABallCarriedAlmostTheLegalMetreIsKickedOrReleased)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.own.resize(2);
    in.ball_m = {0.0, 0.0};
    in.own[1].pos_m = {-0.1, 0.0};
    in.own[1].has_ball = true;
    s.step(in); // possession begins here
    in.own[1].pos_m = {0.65, 0.0};
    in.ball_m = {0.75, 0.0};
    const auto tasks = s.step(in);
    EXPECT_NE(tasks[1].note.find("dribble limit"), std::string::npos);
}

TEST(StrategySkills, ABallPushedWithoutTheBreakbeamCountsAsDribbledFromWhereTheContactBegan)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.own.resize(2);
    in.ball_m = {0.0, 0.0};
    in.own[1].pos_m = {-0.11, 0.0}; // touching (robot + ball radius), the beam does not see it
    s.step(in);
    in.own[1].pos_m = {0.64, 0.0};
    in.ball_m = {0.75, 0.0}; // the ball 0.75 m from where the contact began
    const auto tasks = s.step(in);
    EXPECT_NE(tasks[1].note.find("dribble limit"), std::string::npos) << tasks[1].note;
}

TEST(StrategySkills, AMovingBallPushedAlongIsNotChasedPastTheDribblingLimit)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.own.resize(2);
    in.ball_m = {0.0, 0.0};
    in.ball_vel_m_s = {-1.0, 0.5}; // rolling, in contact: the robot pushes it
    in.own[1].pos_m = {0.1, -0.05};
    s.step(in);
    in.own[1].pos_m = {-0.6, 0.35};
    in.ball_m = {-0.7, 0.4}; // 0.81 m from where the contact began
    const auto tasks = s.step(in);
    EXPECT_NE(tasks[1].note.find("dribble limit"), std::string::npos) << tasks[1].note;
}

TEST(StrategySkills, ABallInTheCornerIsPulledBackFromTheFieldSide)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.ball_m = {4.7, 3.2};
    auto tasks = s.step(in);
    int attacker = -1;
    for (size_t i = 0; i < tasks.size(); ++i) {
        attacker = tasks[i].role == Role::Attacker ? static_cast<int>(i) : attacker;
    }
    ASSERT_GE(attacker, 0);
    EXPECT_NE(tasks[attacker].note.find("recover"), std::string::npos);
    // The approach lies on the field side of the ball, inside the planner's region.
    EXPECT_LT(tasks[attacker].target_m.x(), in.ball_m.x());
    EXPECT_LT(tasks[attacker].target_m.y(), in.ball_m.y());
    // Holding it: drive back into the field.
    in.own[attacker].pos_m = in.ball_m + Vector2d(-0.08, -0.08);
    in.own[attacker].has_ball = true;
    tasks = s.step(in);
    EXPECT_EQ(tasks[attacker].note, "recover: pull the ball off the wall");
    EXPECT_LT(tasks[attacker].target_m.x(), in.ball_m.x() - 0.3);
}

TEST(StrategySkills, TargetsAreNotClampedInsideTheFieldLinesForABallOnTheLine)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.ball_m = {1.0, 3.0}; // on the touch line; aim is the goal (+x, -y)
    for (const auto &t : s.step(in)) {
        if (t.role == Role::Attacker) {
            EXPECT_GT(t.target_m.y(), 3.0 - 1e-9); // behind the ball: beyond the line
        }
    }
}

// A still ball in our defence area with an opponent beside it: the goalie covers the goal
// at first, and clears the ball after 3 s, well before the controller's 10 s Keeper Held Ball.
TEST(StrategySkills, GoalieClearsABallLyingInOurDefenceAreaWithAnOpponentBesideItAfter3s)
{
    StrategyModule s;
    StrategyInput in = scene(Play::Running);
    in.ball_m = {-3.92, 0.89};
    in.opponents.push_back(RobotView{2, {-3.7, 0.95}, kPi, {0.0, 0.0}, false});
    in.t_s = 10.0;
    auto tasks = s.step(in);
    EXPECT_EQ(tasks[0].role, Role::Goalie);
    EXPECT_EQ(tasks[0].note, "cover goal");
    in.t_s = 12.5;
    tasks = s.step(in);
    EXPECT_EQ(tasks[0].note, "cover goal");
    in.t_s = 13.1;
    tasks = s.step(in);
    EXPECT_EQ(tasks[0].note, "clear ball");
    EXPECT_EQ(tasks[0].kick, KickKind::Chip);
    EXPECT_LT((tasks[0].target_m - in.ball_m).norm(), 0.2);
}

// Both attackers at a still ball, the opponent in our spot behind it: we poke the ball
// from where we stand (here sideways, away from neither goal) instead of waiting for the
// spot, which left the ball lying until the controller's No Progress.
TEST(StrategySkills, AttackerWhoseSpotBehindTheBallIsTakenByAnOpponentPokesTheBallFromWhereItStands)
{
    StrategyModule s;
    StrategyInput in = scene(Play::Running);
    in.ball_m = {0.0, 0.0};
    in.own[1].pos_m = {0.0, -0.2};
    in.opponents.push_back(RobotView{4, {-0.17, 0.0}, 0.0, {0.0, 0.0}, false}); // behind the ball
    const auto tasks = s.step(in);
    const RobotTask &t = tasks[1];
    ASSERT_EQ(t.role, Role::Attacker);
    EXPECT_NE(t.note.find("poke"), std::string::npos) << t.note;
    EXPECT_NEAR(wrap_angle(t.target_theta_rad - kPi / 2.0), 0.0, 1e-6);
    EXPECT_LT((t.target_m - Vector2d(0.0, -0.17)).norm(), 0.03);
    // Facing the ball and lined up, it kicks (flat, at most 3 m/s).
    in.own[1].pos_m = {0.0, -0.12};
    in.own[1].theta_rad = kPi / 2.0;
    const RobotTask t2 = s.step(in)[1];
    EXPECT_EQ(t2.kick, KickKind::Flat) << t2.note;
    EXPECT_LE(t2.kick_speed_m_s, 3.0);
    // With nobody in the spot, it goes behind the ball as before.
    in.opponents.clear();
    in.own[1].pos_m = {0.0, -0.2};
    in.own[1].theta_rad = 0.0;
    const RobotTask t3 = s.step(in)[1];
    EXPECT_EQ(t3.note.find("poke"), std::string::npos) << t3.note;
}

TEST(StrategySkills, GoalieStandsOnThePredictedPathOfA4mpsShot)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.ball_m = {-1.5, 0.0};
    const Vector2d d = (Vector2d(-4.5, 0.35) - in.ball_m).normalized();
    in.ball_vel_m_s = 4.0 * d;
    const auto tasks = s.step(in);
    const double line_x = tasks[0].target_m.x();
    const double y_path = in.ball_m.y() + d.y() / d.x() * (line_x - in.ball_m.x());
    EXPECT_EQ(tasks[0].note, "intercept shot");
    EXPECT_NEAR(tasks[0].target_m.y(), y_path, 1e-9);
}

TEST(StrategySkills, DefendersStandOnTheShotLinesJustOutsideTheDefenceArea)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.ball_m = {-1.0, 0.0};
    const FieldGeometry &f = s.config().field;
    const double margin = s.config().margins.target_clearance_m(f);
    for (const auto &t : s.step(in)) {
        if (t.role == Role::Defender) {
            EXPECT_FALSE(f.in_defense_area(t.target_m, Side::Left, margin - 1e-3));
            EXPECT_TRUE(f.in_defense_area(t.target_m, Side::Left, margin + 0.05));
            EXPECT_LT(std::abs(t.target_m.y()), 0.4); // between the ball and the goal mouth
        }
    }
}

TEST(StrategySkills, OpponentsInOurHalfAreMarkedOnTheirGoalSide)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.ball_m = {-0.5, 0.0};
    in.opponents.push_back(RobotView{0, {-0.3, 0.1}, 0.0, {0.0, 0.0}, false}); // at the ball
    in.opponents.push_back(RobotView{1, {-2.0, 2.0}, 0.0, {0.0, 0.0}, false}); // a threat
    const auto tasks = s.step(in);
    int markers = 0;
    for (const auto &t : tasks) {
        if (t.role == Role::Marker) {
            ++markers;
            EXPECT_LT((t.target_m - Vector2d(-2.0, 2.0)).norm(), 0.5);
            EXPECT_LT(t.target_m.x(), -2.0); // goal side
        }
    }
    EXPECT_EQ(markers, 1);
}

TEST(StrategySkills, OurPlacementEndsWithTheRobotLeavingTheBallAtTheTarget)
{
    StrategyModule s;
    StrategyInput in = scene(Play::BallPlacement);
    in.game.ours = true;
    in.game.placement_target_m = {1.0, 1.0};
    in.ball_m = {1.03, 1.0};
    in.own[1].pos_m = {1.03 - 0.1, 1.0};
    in.t_s = 10.0;
    auto tasks = s.step(in);
    // First it lets go and stands still while the ball's backspin is spent...
    EXPECT_EQ(tasks[1].note, "placement done: let go");
    EXPECT_DOUBLE_EQ(tasks[1].dribbler, 0.0);
    EXPECT_LT((tasks[1].target_m - in.own[1].pos_m).norm(), 1e-9);
    // ...then backs off beyond the STOP distance (a force start needs every robot 0.5 m away).
    in.t_s = 10.5;
    tasks = s.step(in);
    EXPECT_EQ(tasks[1].note, "placement done: leave the ball");
    EXPECT_DOUBLE_EQ(tasks[1].dribbler, 0.0);
    EXPECT_GT((tasks[1].target_m - in.ball_m).norm(), 0.5);
}

TEST(StrategySkills, OurPlacerFetchesABallFromOurDefenceAreaAndNobodyElseGoesIn)
{
    StrategyModule s;
    StrategyInput in = scene(Play::BallPlacement);
    in.game.ours = true;
    in.game.placement_target_m = {-3.5, 2.8};
    in.ball_m = {-4.4, 0.6}; // in our defence area, by the post
    in.own[1].pos_m = {-3.2, 1.5};
    const FieldGeometry &f = s.config().field;
    for (const auto &t : s.step(in)) {
        if (t.role == Role::Attacker) {
            EXPECT_FALSE(t.avoid_defense_areas);
            EXPECT_TRUE(f.in_defense_area(t.target_m, Side::Left)) << t.note; // the spot by the ball
        } else if (t.role != Role::Goalie) {
            EXPECT_TRUE(t.avoid_defense_areas);
            EXPECT_FALSE(f.in_defense_area(t.target_m, Side::Left)) << t.note;
        }
    }
}

// Seen in matches: a ball in (or within 0.31 m of) the opponent's defence area was never
// reached, because the placer's spot by the ball was pushed 0.2 m out of the area as in
// STOP; no rule binds robots to that area during ball placement.
TEST(StrategySkills, OurPlacerFetchesABallFromTheOpponentsDefenceAreaAndNobodyElseGoesIn)
{
    StrategyModule s;
    StrategyInput in = scene(Play::BallPlacement);
    in.game.ours = true;
    in.game.placement_target_m = {4.3, -2.8};
    in.ball_m = {3.76, -0.78}; // inside their defence area
    in.own[1].pos_m = {3.0, -1.5};
    const FieldGeometry &f = s.config().field;
    const double reach = f.robot_radius_m + f.ball_radius_m;
    for (const auto &t : s.step(in)) {
        if (t.role == Role::Attacker) {
            EXPECT_FALSE(t.avoid_opponent_defense_area);
            EXPECT_FALSE(t.avoid_opponent_defense_area_extra);
            // The spot on the target side of the ball, within 0.2 m of it (inside the area).
            EXPECT_LT((t.target_m - in.ball_m).norm(), reach + 0.1) << t.note;
            EXPECT_TRUE(f.in_defense_area(t.target_m, Side::Right)) << t.note;
        } else if (t.role != Role::Goalie) {
            EXPECT_TRUE(t.avoid_opponent_defense_area);
            EXPECT_FALSE(f.in_defense_area(t.target_m, Side::Right, 0.2)) << t.note;
        }
    }
}

// Pulling the ball with an opponent on the line 0.5 m behind (one that keeps 0.6 m from
// the ball and makes way only as it comes nearer): the placer drives straight back up to
// the robot's clearance from it, not round it (which it cannot do holding the ball).
TEST(StrategySkills, OurPlacerPullingTowardsARobotOnTheLineDrivesStraightUpToItsClearance)
{
    StrategyModule s;
    StrategyInput in = scene(Play::BallPlacement);
    in.game.ours = true;
    in.game.placement_target_m = {2.0, 0.0};
    in.own[1].pos_m = {0.0, 0.0};
    in.own[1].theta_rad = kPi; // facing the ball at -x, the target behind
    in.own[1].has_ball = true;
    in.ball_m = {-0.09, 0.0};
    in.opponents.push_back(RobotView{3, {0.5, 0.02}, kPi, {0.0, 0.0}, false});
    const RobotTask t = s.step(in)[1];
    EXPECT_EQ(t.note, "pull ball to placement (way blocked)");
    EXPECT_TRUE(t.straight_only);
    EXPECT_NEAR(t.target_m.y(), 0.0, 1e-9);      // on the line
    EXPECT_GT(t.target_m.x(), 0.2);              // it goes on...
    EXPECT_LT(t.target_m.x(), 0.5 - 2.0 * 0.09); // ...short of touching the robot
    in.opponents.clear();
    EXPECT_EQ(s.step(in)[1].note, "pull ball to placement");
}

TEST(StrategySkills, TheirPlacementAlongOurGoalLineSendsUsToTheFieldSideOfTheLine)
{
    StrategyModule s;
    StrategyInput in = scene(Play::BallPlacement);
    in.game.ours = false;
    in.ball_m = {-4.52, 1.1}; // behind our goal line, placed to the corner kick spot
    in.game.placement_target_m = {-4.3, 2.8};
    in.own[1].pos_m = {-4.68, 1.72}; // between the line and the wall
    const FieldGeometry &f = s.config().field;
    const double runoff = s.config().margins.runoff_m(f);
    for (const auto &t : s.step(in)) {
        if (t.role == Role::Goalie) {
            continue;
        }
        const Vector2d ab = in.game.placement_target_m - in.ball_m;
        const double u = std::clamp((t.target_m - in.ball_m).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        EXPECT_GE((in.ball_m + u * ab - t.target_m).norm(), 0.5) << t.note;
        EXPECT_LE(std::abs(t.target_m.x()), f.half_length_m() + runoff + 1e-9) << t.note;
    }
}

TEST(StrategySkills, TheirPlacementKeepsUsHalfAMetreFromTheBallToTargetLine)
{
    StrategyModule s;
    StrategyInput in = scene(Play::BallPlacement);
    in.game.ours = false;
    in.ball_m = {-2.0, 0.0};
    in.game.placement_target_m = {1.0, 0.0};
    in.own[1].pos_m = {-1.0, 0.1}; // on the line
    const auto tasks = s.step(in);
    for (size_t i = 0; i < tasks.size(); ++i) {
        const RobotTask &t = tasks[i];
        if (t.role == Role::Goalie) {
            continue;
        }
        const Vector2d ab = in.game.placement_target_m - in.ball_m;
        const double u = std::clamp((t.target_m - in.ball_m).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
        EXPECT_GE((in.ball_m + u * ab - t.target_m).norm(), 0.5) << t.note;
        if (i == 1) {
            // Inside the corridor: out by the shortest way (0.1 m from the line: 0.55 m
            // sideways), not kept out of the corridor it stands in.
            EXPECT_LT((t.target_m - in.own[1].pos_m).norm(), 0.6) << t.note;
            EXPECT_TRUE(t.keep_out.empty());
        } else {
            ASSERT_EQ(t.keep_out.size(), 1u);
        }
    }
}

// Caught between the line and the touch-line wall when their placement began (seen in
// matches: the robot stayed there looking for a way round the corridor's ends, 2 s, a
// foul): straight across the line to the field side.
TEST(StrategySkills, TheirPlacementAlongTheTouchLineSendsARobotCaughtAtTheWallAcrossTheLine)
{
    StrategyModule s;
    StrategyInput in = scene(Play::BallPlacement);
    in.game.ours = false;
    in.ball_m = {4.0, 2.87};
    in.game.placement_target_m = {1.82, 2.8};
    in.own[3].pos_m = {3.25, 3.19}; // at the wall, 0.4 m from the line
    const auto tasks = s.step(in);
    const RobotTask &t = tasks[3];
    EXPECT_TRUE(t.keep_out.empty()) << t.note;
    // The field side, 0.6 m from the line and more, at most 1.2 m from where it stands.
    EXPECT_LT(t.target_m.y(), 2.8 - 0.6) << t.note;
    EXPECT_LT((t.target_m - in.own[3].pos_m).norm(), 1.2) << t.note;
}

TEST(StrategySkills, WithOneRobotTooManyTheHighestIdLeavesTheFieldAtTheTouchLine)
{
    StrategyModule s;
    StrategyInput in = scene();
    in.game.max_robots = 5;
    const auto tasks = s.step(in);
    EXPECT_EQ(tasks[5].role, Role::Substitute);
    EXPECT_GT(std::abs(tasks[5].target_m.y()), 3.0 + 0.09); // its centre off the field
    EXPECT_LT(tasks[5].target_m.x(), 0.0);                  // in our half
    int subs = 0;
    for (const auto &t : tasks) {
        subs += t.role == Role::Substitute ? 1 : 0;
    }
    EXPECT_EQ(subs, 1);
}

TEST(SimplePolicy, EveryFieldRobotGoesForTheBallAndKeepsHalfAMetreInStop)
{
    SimplePolicy p;
    StrategyInput in = scene();
    in.ball_m = {0.0, 0.0};
    for (const auto &t : p.step(in)) {
        if (t.role != Role::Goalie) {
            EXPECT_LT((t.target_m - in.ball_m).norm(), 0.2);
        }
    }
    in.game.play = Play::Stop;
    in.own[1].pos_m = {-0.2, 0.0};
    for (const auto &t : p.step(in)) {
        if (t.role != Role::Goalie) {
            EXPECT_GE((t.target_m - in.ball_m).norm(), 0.5);
            EXPECT_LE(t.max_speed_m_s, 1.5);
        }
    }
    in.game.play = Play::Halt;
    for (const auto &t : p.step(in)) {
        EXPECT_TRUE(t.stop);
    }
}

} // namespace
} // namespace skuba::ai

namespace skuba::ai {
namespace {

// Two robots 8 m apart driven towards each other along x at 3 m/s command, each step of 1/60 s
// limited by limit_closing_speed; each robot follows its command 0.05 s late with at most
// 2 m/s^2. Returns the closing speed when the centres are 0.18 m apart.
double closing_speed_at_touch_m_s(bool b_moves, bool b_limited)
{
    const double dt = 1.0 / 60.0, delay = 0.05, accel = 2.0; // sideways limit
    const ClosingSpeedLimit lim;
    Vector2d pa(0.0, 0.0), va(3.0, 0.0), pb(8.0, 0.0), vb(b_moves ? -3.0 : 0.0, 0.0);
    std::vector<Vector2d> qa, qb; // commands in flight
    for (int step = 0; step < 600; ++step) {
        if ((pb - pa).norm() <= 0.18) {
            return (va - vb).dot((pb - pa).normalized());
        }
        qa.push_back(limit_closing_speed(pa, {3.0, 0.0}, {pb}, {vb}, 1.5, 0.18, lim));
        const Vector2d want_b(b_moves ? -3.0 : 0.0, 0.0);
        qb.push_back(b_limited ? limit_closing_speed(pb, want_b, {pa}, {va}, 1.5, 0.18, lim) : want_b);
        const std::size_t lag = static_cast<std::size_t>(std::lround(delay / dt));
        auto follow = [&](Vector2d &v, const std::vector<Vector2d> &q) {
            if (q.size() > lag) {
                const Vector2d dv = q[q.size() - 1 - lag] - v;
                v += dv.norm() > accel * dt ? Vector2d(dv.normalized() * accel * dt) : dv;
            }
        };
        follow(va, qa);
        follow(vb, qb);
        pa += va * dt;
        pb += vb * dt;
    }
    return 0.0; // they stopped short
}

TEST(Skills, ARobotAt3mpsTowardsAStandingOpponentTouchesItBelowTheCrashSpeedOf1p5mps)
{
    const double c = closing_speed_at_touch_m_s(false, false);
    EXPECT_GT(c, 0.3); // it still gets there (a ball contest), not stopping short
    EXPECT_LT(c, 1.5);
}

TEST(Skills, TwoLimitedRobotsAt3mpsHeadOnTouchBelowTheCrashSpeedOf1p5mps)
{
    const double c = closing_speed_at_touch_m_s(true, true);
    EXPECT_GT(c, 0.3);
    EXPECT_LT(c, 1.5);
}

TEST(Skills, ClosingSpeedLimitLeavesSidewaysAndAwayMotionAndNeverRetreats)
{
    const ClosingSpeedLimit lim;
    // An opponent 0.3 m ahead (+x): 3 m/s along y passes it untouched, and so does 3 m/s away.
    const Vector2d side = limit_closing_speed({0, 0}, {0.0, 3.0}, {{0.3, 0.0}}, {{0.0, 0.0}}, 1.5, 0.18, lim);
    EXPECT_NEAR((side - Vector2d(0.0, 3.0)).norm(), 0.0, 1e-12);
    const Vector2d away =
        limit_closing_speed({0, 0}, {-3.0, 0.0}, {{0.3, 0.0}}, {{0.0, 0.0}}, 1.5, 0.18, lim);
    EXPECT_NEAR((away - Vector2d(-3.0, 0.0)).norm(), 0.0, 1e-12);
    // Diagonal at 3 m/s: the part towards the opponent is cut, the sideways 2.12 m/s kept.
    const Vector2d diag = limit_closing_speed({0, 0}, Vector2d(1.0, 1.0).normalized() * 3.0, {{0.3, 0.0}},
                                              {{0.0, 0.0}}, 1.5, 0.18, lim);
    EXPECT_NEAR(diag.y(), 3.0 / std::sqrt(2.0), 1e-12);
    EXPECT_LT(diag.x(), 1.5);
    // An opponent ramming at 3 m/s: we stand (no retreat ordered), at 0 along the line.
    const Vector2d rammed =
        limit_closing_speed({0, 0}, {1.0, 0.0}, {{0.3, 0.0}}, {{-3.0, 0.0}}, 1.5, 0.18, lim);
    EXPECT_NEAR(rammed.x(), 0.0, 1e-12);
    // Beyond 5 m nothing changes.
    const Vector2d far = limit_closing_speed({0, 0}, {3.0, 0.0}, {{5.1, 0.0}}, {{-3.0, 0.0}}, 1.5, 0.18, lim);
    EXPECT_NEAR(far.x(), 3.0, 1e-12);
}

} // namespace
} // namespace skuba::ai
