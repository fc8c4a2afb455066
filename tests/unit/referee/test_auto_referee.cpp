// The auto-referee's detections from scripted ground truth: each rule triggered, and a
// near miss that is not. Blue defends the -x goal, yellow the +x goal (first half).
#include <gtest/gtest.h>

#include "match_script.hpp"

namespace skuba::referee::test {
namespace {

constexpr double kHl = 4.5; // Division B defaults (common/field_geometry.hpp)
constexpr double kHw = 3.0;
constexpr double kR = 0.0215;

// The robot touches the ball from behind (against the kick direction), then the ball
// leaves at velocity v while the robot stays.
void touch_and_kick(MatchScript &m, Team t, int id, double x, double y, double vx, double vy, double vz = 0.0)
{
    Eigen::Vector2d dir(vx, vy);
    dir = dir.norm() > 1e-9 ? Eigen::Vector2d(dir.normalized()) : Eigen::Vector2d(1.0, 0.0);
    m.ball(x, y);
    m.place(t, id, x - 0.1 * dir.x(), y - 0.1 * dir.y());
    m.step();
    m.w.ball->velocity = {vx, vy, vz};
    m.step();
}

TEST(AutoRefereeGoal, WholeBallOverTheGoalLineBetweenThePostsBelowTheBarScoresForTheAttacker)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Blue, 3, 3.0, 0.2, 3.0, 0.0);
    m.run_s(1.0);
    ASSERT_EQ(m.count(+E::TYPE_GOAL), 1);
    const auto *g = m.find(+E::TYPE_GOAL);
    EXPECT_EQ(g->by_team, +E::TEAM_BLUE);
    EXPECT_EQ(g->by_bot, 3);
    EXPECT_NEAR(g->location_x, kHl + kR, 1e-6);
    EXPECT_EQ(m.msg.blue.score, 1);
    EXPECT_EQ(m.msg.yellow.score, 0);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_PREPARE_KICKOFF_YELLOW); // the conceding team kicks off
    EXPECT_NEAR(m.designated().norm(), 0.0, 1e-9);
    ASSERT_EQ(m.ref->statistics().goals.size(), 1u);
    EXPECT_EQ(m.ref->statistics().goals[0].robot_id, 3);
    // Ball Placement, rule 1: the referee (here the game controller) places the ball for
    // the kick-off, then the conceding team kicks off.
    m.place(Team::Blue, 3, -2.0, 0.5);
    m.w.ball->velocity.setZero();
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_PREPARE_KICKOFF_YELLOW, 10.0));
    ASSERT_EQ(m.ball_moves.size(), 1u);
    EXPECT_NEAR(m.ball_moves[0].ball.x, 0.0, 1e-12);
    EXPECT_EQ(m.ref->statistics().auto_placement_reasons.at("kick-off"), 1);
}

TEST(AutoRefereeGoal, TeamsPlacingForKickoffsStillLeaveABallInsideTheGoalToTheReferee)
{
    MatchScript m;
    m.cfg.teams_place_kickoff_and_penalty = true;
    m.to_running();
    touch_and_kick(m, Team::Blue, 3, 3.0, 0.2, 3.0, 0.0);
    m.run_s(0.52);
    m.w.ball->velocity.setZero(); // at rest inside the goal
    m.place(Team::Blue, 3, -2.0, 0.5);
    ASSERT_EQ(m.count(+E::TYPE_GOAL), 1);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_PREPARE_KICKOFF_YELLOW, 10.0));
    EXPECT_EQ(m.ref->statistics().auto_placement_reasons.at("the ball is in or behind a goal"), 1);
}

TEST(AutoRefereeGoal, BallOneMillimetreShortOfTheGoalLineIsNeitherGoalNorOut)
{
    MatchScript m;
    m.to_running();
    m.ball(kHl + kR - 0.001, 0.0); // the ball's inner edge 1 mm inside the line
    m.run_s(2.0);
    EXPECT_EQ(m.count(+E::TYPE_POSSIBLE_GOAL), 0);
    EXPECT_EQ(m.count(+E::TYPE_BALL_LEFT_FIELD_GOAL_LINE), 0);
    EXPECT_TRUE(m.in_play());
    m.ball(kHl + kR + 0.001, 0.0); // 1 mm beyond: wholly over the line
    m.step();
    EXPECT_EQ(m.count(+E::TYPE_GOAL), 1);
}

TEST(AutoRefereeGoal, BallOverTheGoalWallsIsAGoalLineOutNotAGoal)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Blue, 3, 3.0, 0.0, 3.0, 0.0);
    m.w.ball->position.z() = 0.30; // 0.30 m up, the goal is 0.16 m high
    m.run_s(0.7);
    EXPECT_EQ(m.count(+E::TYPE_POSSIBLE_GOAL), 0);
    EXPECT_EQ(m.count(+E::TYPE_GOAL), 0);
    EXPECT_EQ(m.count(+E::TYPE_BALL_LEFT_FIELD_GOAL_LINE), 1);
    EXPECT_EQ(m.msg.blue.score, 0);
    // Blue touched it last over yellow's goal line: goal kick for yellow, 1 m from the line.
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
    EXPECT_NEAR(m.designated().x(), kHl - 1.0, 1e-9);
}

TEST(AutoRefereeGoal, ChipAboveFifteenCentimetresAfterTheScorersTouchIsAnInvalidGoal)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Blue, 3, 3.0, 0.2, 3.0, 0.0);
    m.w.ball->position.z() = 0.20 + kR; // lifted 0.20 m
    m.step();
    m.w.ball->position.z() = kR; // back on the ground before the goal
    m.run_s(1.0);
    EXPECT_EQ(m.count(+E::TYPE_POSSIBLE_GOAL), 1);
    EXPECT_EQ(m.count(+E::TYPE_INVALID_GOAL), 1);
    EXPECT_EQ(m.count(+E::TYPE_GOAL), 0);
    EXPECT_EQ(m.msg.blue.score, 0);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW); // as over the goal line: goal kick
}

TEST(AutoRefereeGoal, ChipOfFourteenCentimetresCounts)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Blue, 3, 3.0, 0.2, 3.0, 0.0);
    m.w.ball->position.z() = 0.14 + kR;
    m.step();
    m.w.ball->position.z() = kR;
    m.run_s(1.0);
    EXPECT_EQ(m.count(+E::TYPE_GOAL), 1);
    EXPECT_EQ(m.msg.blue.score, 1);
}

TEST(AutoRefereeBallOut, TouchLineThrowInIsPlacedTwentyCentimetresInForTheOtherTeam)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Blue, 2, 1.0, 2.5, 0.0, 2.0);
    m.run_s(0.5);
    const auto *e = m.find(+E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->by_team, +E::TEAM_BLUE);
    EXPECT_NEAR(e->location_x, 1.0, 1e-6);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
    EXPECT_NEAR(m.designated().x(), 1.0, 1e-6);
    EXPECT_NEAR(m.designated().y(), kHw - 0.2, 1e-9);
}

TEST(AutoRefereeBallOut, BallOneMillimetreShortOfTheTouchLineStaysIn)
{
    MatchScript m;
    m.to_running();
    m.ball(1.0, kHw + kR - 0.001);
    m.run_s(1.0);
    EXPECT_EQ(m.count(+E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE), 0);
    m.ball(1.0, kHw + kR + 0.001);
    m.step();
    EXPECT_EQ(m.count(+E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE), 1);
}

TEST(AutoRefereeBallOut, ThrowInNearACornerKeepsTwentyCentimetresFromTheGoalLine)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Yellow, 2, 4.45, -2.9, 0.0, -2.0);
    m.run_s(0.5);
    ASSERT_EQ(m.count(+E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE), 1);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_BLUE);
    EXPECT_NEAR(m.designated().x(), kHl - 0.2, 1e-9);
    EXPECT_NEAR(m.designated().y(), -(kHw - 0.2), 1e-9);
}

TEST(AutoRefereeBallOut, AttackerOverTheGoalLineGivesAGoalKickOneMetreOut)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Blue, 2, 4.0, 1.5, 2.0, 0.0); // from yellow's half: not aimless
    m.run_s(0.5);
    ASSERT_EQ(m.count(+E::TYPE_BALL_LEFT_FIELD_GOAL_LINE), 1);
    EXPECT_EQ(m.count(+E::TYPE_AIMLESS_KICK), 0);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
    EXPECT_NEAR(m.designated().x(), kHl - 1.0, 1e-9);
    EXPECT_NEAR(m.designated().y(), kHw - 0.2, 1e-9);
}

TEST(AutoRefereeBallOut, DefenderOverItsOwnGoalLineGivesACornerKick)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Yellow, 2, 4.0, -1.5, 2.0, 0.0);
    m.run_s(0.5);
    ASSERT_EQ(m.count(+E::TYPE_BALL_LEFT_FIELD_GOAL_LINE), 1);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_BLUE);
    EXPECT_NEAR(m.designated().x(), kHl - 0.2, 1e-9);
    EXPECT_NEAR(m.designated().y(), -(kHw - 0.2), 1e-9);
}

TEST(AutoRefereeBallOut, KickFromOwnHalfOverTheOpponentGoalLineIsAimless)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Blue, 2, -1.0, 1.3, 4.0, -0.3);
    m.run_s(2.0);
    const auto *e = m.find(+E::TYPE_AIMLESS_KICK);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->by_team, +E::TEAM_BLUE);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
    // The free kick is taken where the ball was kicked.
    EXPECT_NEAR(m.designated().x(), -1.0, 0.05);
    EXPECT_NEAR(m.designated().y(), 1.3, 0.01);
}

TEST(AutoRefereeStop, RobotAtOnePointSixMetresPerSecondAfterTheGraceIsTooFast)
{
    MatchScript m;
    m.cfg.rules.stop_min_us = 10'000'000; // keep the STOP long enough to watch it
    m.to_running();
    m.ball(1.0, 2.9, -1, 0.0, 1.0);
    m.run_s(0.5); // out: STOP
    ASSERT_EQ(m.msg.command, +R::COMMAND_STOP);
    m.place(Team::Blue, 4, -3.0, -2.0, 1.6, 0.0); // fast, but within the 2 s grace
    m.run_s(1.0);
    EXPECT_EQ(m.count(+E::TYPE_BOT_TOO_FAST_IN_STOP), 0);
    m.place(Team::Blue, 4, -3.0, -2.0, 1.4, 0.0);
    m.place(Team::Yellow, 4, 3.0, -2.0, -1.6, 0.0);
    m.run_s(0.8);
    ASSERT_EQ(m.count(+E::TYPE_BOT_TOO_FAST_IN_STOP), 1);
    const auto *e = m.find(+E::TYPE_BOT_TOO_FAST_IN_STOP);
    EXPECT_EQ(e->by_team, +E::TEAM_YELLOW);
    EXPECT_EQ(e->by_bot, 4);
    EXPECT_NEAR(e->speed, 1.6, 1e-5);
    EXPECT_EQ(m.msg.yellow.foul_counter, 1);
    EXPECT_EQ(m.msg.blue.foul_counter, 0);
}

TEST(AutoRefereeStop, RobotAtFortyNineCentimetresFromTheBallIsRecordedWithoutSanctionFiftyOneIsNot)
{
    MatchScript m;
    m.cfg.rules.stop_min_us = 10'000'000; // keep the STOP long enough to watch it
    m.to_running();
    m.ball(1.0, 2.9, -1, 0.0, 1.0);
    m.run_s(0.3);
    ASSERT_EQ(m.msg.command, +R::COMMAND_STOP);
    m.ball(0.0, 0.0);
    m.place(Team::Blue, 4, -0.51, 0.0);
    m.run_s(2.5);
    EXPECT_EQ(m.count(+E::TYPE_DEFENDER_TOO_CLOSE_TO_KICK_POINT), 0);
    m.place(Team::Blue, 4, -0.49, 0.0);
    m.step();
    ASSERT_EQ(m.count(+E::TYPE_DEFENDER_TOO_CLOSE_TO_KICK_POINT), 1);
    // The rule book ("Stop") has no automatic sanction: no foul counted.
    EXPECT_EQ(m.msg.blue.foul_counter, 0);
    EXPECT_TRUE(m.ref->statistics().fouls.empty());
}

TEST(AutoRefereeFreeKick, DefenderAtFortyNineCentimetresAtTheOpponentFreeKickCommitsAFoul)
{
    for (const double d : {0.51, 0.49}) {
        MatchScript m;
        m.to_running();
        touch_and_kick(m, Team::Blue, 2, 1.0, 2.5, 0.0, 2.0); // throw-in for yellow at (1.0, 2.8)
        m.place(Team::Blue, 2, -2.0, 2.0);
        m.run_s(0.5);
        m.ball(1.0, kHw - 0.2); // the ball where it should be
        ASSERT_TRUE(m.run_until_command(+R::COMMAND_DIRECT_FREE_YELLOW, 20.0));
        m.place(Team::Blue, 3, 1.0 - d, kHw - 0.2);
        m.step(5);
        EXPECT_EQ(m.count(+E::TYPE_DEFENDER_TOO_CLOSE_TO_KICK_POINT), d < 0.5 ? 1 : 0) << d;
        EXPECT_EQ(m.msg.blue.foul_counter, d < 0.5 ? 1 : 0) << d;
    }
}

TEST(AutoRefereeDefenseArea, AttackerPartlyInsideTheOpponentAreaTouchingTheBallFouls)
{
    for (const double gap : {0.001, -0.001}) { // robot edge 1 mm outside / inside the area
        MatchScript m;
        m.to_running();
        const double x = kHl - 1.0 - 0.09 - gap; // the area's front face at x = 3.5
        m.ball(x + 0.1, 0.0);
        m.place(Team::Blue, 3, x, 0.0);
        m.step(3);
        EXPECT_EQ(m.count(+E::TYPE_ATTACKER_TOUCHED_BALL_IN_DEFENSE_AREA), gap < 0 ? 1 : 0) << gap;
        EXPECT_EQ(m.msg.command, +R::COMMAND_NORMAL_START) << "a non-stopping foul";
        EXPECT_EQ(m.msg.blue.foul_counter, gap < 0 ? 1 : 0);
    }
}

TEST(AutoRefereeDefenseArea, DefenderWhollyInsideItsOwnAreaTouchingTheBallGivesAPenalty)
{
    MatchScript m;
    m.to_running();
    m.place(Team::Blue, 0, -4.4, 0.5); // the keeper may
    m.ball(-4.0, 0.0);
    m.place(Team::Blue, 0, -4.1, 0.0);
    m.step(3);
    EXPECT_EQ(m.count(+E::TYPE_DEFENDER_IN_DEFENSE_AREA), 0);
    m.place(Team::Blue, 0, -4.4, 0.8);
    m.place(Team::Blue, 2, -4.1, 0.0); // a field player
    m.step(3);
    ASSERT_EQ(m.count(+E::TYPE_DEFENDER_IN_DEFENSE_AREA), 1);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_PREPARE_PENALTY_YELLOW);
    const Eigen::Vector2d mark = m.cfg.field.penalty_mark(Side::Left);
    EXPECT_NEAR((m.designated() - mark).norm(), 0.0, 1e-9);
}

TEST(AutoRefereeBallSpeed, KickAtSixPointSixMetresPerSecondIsTooFastSixPointFourIsNot)
{
    for (const double v : {6.4, 6.6}) {
        MatchScript m;
        m.to_running();
        touch_and_kick(m, Team::Yellow, 2, 0.0, 1.0, -v, 0.0);
        m.step(2);
        EXPECT_EQ(m.count(+E::TYPE_BOT_KICKED_BALL_TOO_FAST), v > 6.5 ? 1 : 0) << v;
        if (v > 6.5) {
            EXPECT_EQ(m.find(+E::TYPE_BOT_KICKED_BALL_TOO_FAST)->by_team, +E::TEAM_YELLOW);
            EXPECT_EQ(m.msg.yellow.foul_counter, 1);
        }
    }
}

TEST(AutoRefereeCrash, FasterRobotIsAtFaultAboveOnePointFiveMetresPerSecond)
{
    for (const double v : {1.4, 1.6}) {
        MatchScript m;
        m.to_running();
        m.place(Team::Blue, 3, -1.0, -1.0, v, 0.0);
        m.place(Team::Yellow, 3, -1.0 + 0.30, -1.0);
        m.run_s(0.2);
        EXPECT_EQ(m.count(+E::TYPE_BOT_CRASH_UNIQUE), v > 1.5 ? 1 : 0) << v;
        if (v > 1.5) {
            const auto *e = m.find(+E::TYPE_BOT_CRASH_UNIQUE);
            EXPECT_EQ(e->by_team, +E::TEAM_BLUE);
            EXPECT_EQ(e->by_bot, 3);
            EXPECT_EQ(e->victim_bot, 3);
            EXPECT_EQ(m.msg.blue.foul_counter, 1);
            EXPECT_EQ(m.msg.yellow.foul_counter, 0);
        }
    }
}

TEST(AutoRefereeCrash, EqualSpeedsHeadOnAreADrawnCrashBothTeamsAtFault)
{
    MatchScript m;
    m.to_running();
    m.place(Team::Blue, 3, -1.0, -1.0, 1.0, 0.0);
    m.place(Team::Yellow, 3, -0.7, -1.0, -1.0, 0.0);
    m.run_s(0.2);
    ASSERT_EQ(m.count(+E::TYPE_BOT_CRASH_DRAWN), 1);
    EXPECT_EQ(m.msg.blue.foul_counter, 1);
    EXPECT_EQ(m.msg.yellow.foul_counter, 1);
}

TEST(AutoRefereePushing, PushingTheOpponentOverTwentyCentimetresOnTheBallIsAFoul)
{
    for (const double d : {0.15, 0.25}) {
        MatchScript m;
        m.to_running();
        // Ball between the two robots, both on it, travelling together towards yellow.
        m.ball(0.5, -1.0);
        m.place(Team::Blue, 3, 0.4, -1.0);
        m.place(Team::Yellow, 3, 0.6, -1.0);
        m.step();
        const int steps = static_cast<int>(d / 0.005);
        for (int i = 0; i < steps; ++i) {
            m.w.ball->position.x() += 0.005;
            m.robot(Team::Blue, 3).position.x() += 0.005;
            m.robot(Team::Yellow, 3).position.x() += 0.005;
            m.step();
        }
        EXPECT_EQ(m.count(+E::TYPE_BOT_PUSHED_BOT), d > 0.2 ? 1 : 0) << d;
        if (d > 0.2) {
            EXPECT_EQ(m.find(+E::TYPE_BOT_PUSHED_BOT)->by_team, +E::TEAM_BLUE);
            EXPECT_EQ(m.msg.command, +R::COMMAND_STOP);
            EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
        }
    }
}

TEST(AutoRefereeDribbling, DribblingOnePointZeroOneMetresIsAFoulZeroPointNineNineIsNot)
{
    for (const double d : {0.99, 1.01}) {
        MatchScript m;
        m.to_running();
        m.ball(-1.0, 1.0);
        m.place(Team::Blue, 3, -1.1, 1.0);
        m.step();
        const int steps = static_cast<int>(std::lround(d / 0.01));
        for (int i = 0; i < steps; ++i) {
            m.w.ball->position.x() += 0.01;
            m.robot(Team::Blue, 3).position.x() += 0.01;
            m.step();
        }
        EXPECT_EQ(m.count(+E::TYPE_BOT_DRIBBLED_BALL_TOO_FAR), d > 1.0 ? 1 : 0) << d;
        if (d > 1.0) {
            EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
            EXPECT_EQ(m.msg.blue.foul_counter, 1);
        }
    }
}

// A free kick for blue at (1.0, 2.8), taken by blue 2.
MatchScript free_kick_taken_by_blue()
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Yellow, 2, 1.0, 2.5, 0.0, 2.0);
    m.place(Team::Yellow, 2, 2.0, 0.0);
    m.run_s(0.5);
    m.ball(1.0, kHw - 0.2);
    EXPECT_TRUE(m.run_until_command(+R::COMMAND_DIRECT_FREE_BLUE, 20.0));
    touch_and_kick(m, Team::Blue, 2, 1.0, kHw - 0.2, 1.0, 0.0);
    m.run_s(0.1); // 0.1 m: in play, and the kicker separated
    m.w.ball->velocity.setZero();
    m.run_s(0.1);
    EXPECT_TRUE(m.in_play());
    return m;
}

TEST(AutoRefereeDoubleTouch, KickerTouchingAgainBeforeAnotherRobotIsADoubleTouch)
{
    MatchScript m = free_kick_taken_by_blue();
    const Eigen::Vector2d b = m.w.ball->position.head<2>();
    m.place(Team::Blue, 2, b.x() - 0.1, b.y());
    m.step(2);
    ASSERT_EQ(m.count(+E::TYPE_ATTACKER_DOUBLE_TOUCHED_BALL), 1);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
    EXPECT_EQ(m.msg.blue.foul_counter, 0); // not a foul
}

TEST(AutoRefereeDoubleTouch, KickerTouchingAfterAnotherRobotIsNoDoubleTouch)
{
    MatchScript m = free_kick_taken_by_blue();
    const Eigen::Vector2d b = m.w.ball->position.head<2>();
    m.place(Team::Blue, 4, b.x() + 0.1, b.y());
    m.step(2);
    m.place(Team::Blue, 4, -2.0, 0.5);
    m.step(2);
    m.place(Team::Blue, 2, b.x() - 0.1, b.y());
    m.step(2);
    EXPECT_EQ(m.count(+E::TYPE_ATTACKER_DOUBLE_TOUCHED_BALL), 0);
}

TEST(AutoRefereeShots, KickTowardsTheGoalIsAShotKickElsewhereIsNot)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Blue, 3, 0.0, 1.0, 2.0, -0.25); // aimed inside the posts
    m.run_s(0.2);
    touch_and_kick(m, Team::Blue, 3, 0.0, 1.0, 0.0, 2.0); // across the field
    m.run_s(0.1);
    EXPECT_EQ(m.ref->statistics().shots[0], 1);
    EXPECT_EQ(m.ref->statistics().shots[1], 0);
}

TEST(AutoRefereePlacement, OpponentWithinHalfAMetreOfThePlacementLineOverTwoSecondsInterferes)
{
    MatchScript m;
    m.to_running();
    touch_and_kick(m, Team::Blue, 2, 1.0, 2.5, 0.0, 2.0);
    m.place(Team::Blue, 2, -2.0, 2.0);
    m.run_s(0.5);
    m.ball(0.0, 1.0); // away from the target (1.0, 2.8): yellow places
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_BALL_PLACEMENT_YELLOW, 10.0));
    m.place(Team::Blue, 3, 0.5, 1.9 + 0.45); // 0.45 m from the line ball-target... roughly
    m.run_s(1.9);
    EXPECT_EQ(m.count(+E::TYPE_BOT_INTERFERED_PLACEMENT), 0);
    m.run_s(0.3);
    EXPECT_EQ(m.count(+E::TYPE_BOT_INTERFERED_PLACEMENT), 1);
    EXPECT_EQ(m.msg.blue.foul_counter, 1);
}

TEST(AutoRefereeDefenseArea, AttackerWithinTwentyCentimetresOfTheOpponentAreaInStopFoulsAfterTheGrace)
{
    MatchScript m;
    m.cfg.rules.stop_min_us = 10'000'000; // keep the STOP long enough to watch it
    m.to_running();
    m.ball(1.0, 2.9, -1, 0.0, 1.0);
    m.run_s(0.3);
    ASSERT_EQ(m.msg.command, +R::COMMAND_STOP);
    m.place(Team::Blue, 4, 3.5 - 0.09 - 0.21, 0.0);       // 0.21 m from yellow's area
    m.place(Team::Blue, 5, 3.5 - 0.09 - 0.19, 1.0 - 0.5); // 0.19 m
    m.run_s(2.5);
    ASSERT_EQ(m.count(+E::TYPE_ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA), 1);
    EXPECT_EQ(m.find(+E::TYPE_ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA)->by_bot, 5);
}

} // namespace
} // namespace skuba::referee::test

namespace skuba::referee::test {
namespace {

TEST(AutoRefereeGoal, AGoalWithinTwoSecondsOfTheScorersNonStoppingFoulIsInvalid)
{
    for (const double wait_s : {1.0, 2.5}) {
        MatchScript m;
        m.to_running();
        m.place(Team::Blue, 4, -1.0, -2.5, 2.0, 0.0); // blue crashes into yellow: a non-stopping foul
        m.place(Team::Yellow, 4, -0.7, -2.5);
        m.run_s(0.1);
        m.place(Team::Blue, 4, -2.0, -2.0);
        m.place(Team::Yellow, 4, 2.0, -2.0);
        ASSERT_EQ(m.count(+E::TYPE_BOT_CRASH_UNIQUE), 1);
        m.run_s(wait_s - 0.6);
        m.ball(4.0, 0.2, -1, 2.0, 0.0); // 0.26 s to the line
        m.run_s(0.5);
        EXPECT_EQ(m.count(+E::TYPE_GOAL), wait_s > 2.0 ? 1 : 0) << wait_s;
        EXPECT_EQ(m.count(+E::TYPE_INVALID_GOAL), wait_s > 2.0 ? 0 : 1) << wait_s;
    }
}

} // namespace
} // namespace skuba::referee::test
