// The game controller from scripted ground truth: every command's follow-up, the
// automatic continuation, stage timers, cards that expire, placements and their
// failures, and the controller's own events.
#include <gtest/gtest.h>

#include "match_script.hpp"

namespace skuba::referee::test {
namespace {

constexpr double kHw = 3.0;

// Crash a blue robot into a yellow one at 2 m/s (a non-stopping foul by blue); each
// call uses another pair, far from the ball.
void blue_crashes(MatchScript &m, int blue_id, int yellow_id)
{
    m.place(Team::Blue, blue_id, -1.0, -2.5, 2.0, 0.0);
    m.place(Team::Yellow, yellow_id, -0.7, -2.5);
    m.run_s(0.1);
    m.place(Team::Blue, blue_id, -2.0, -2.5 + blue_id);
    m.place(Team::Yellow, yellow_id, 2.0, -2.5 + yellow_id);
    m.step();
}

// A ball over the touch line at (1.0, 3.0) last touched by blue: throw-in for yellow.
void blue_puts_ball_out(MatchScript &m)
{
    m.ball(1.0, 2.5);
    m.place(Team::Blue, 2, 1.0, 2.4);
    m.step();
    m.w.ball->velocity = {0.0, 2.0, 0.0};
    m.step();
    m.place(Team::Blue, 2, -2.0, -0.5);
    m.run_s(0.4);
    m.w.ball->velocity.setZero();
}

TEST(GameControllerStart, HaltThenStopThenKickoffPreparationThenNormalStartAndTheFirstHalfClock)
{
    MatchScript m;
    m.start();
    m.lineup();
    m.ball(0.0, 0.0);
    m.step();
    EXPECT_EQ(m.msg.stage, +R::STAGE_NORMAL_FIRST_HALF_PRE);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP);
    EXPECT_TRUE(m.msg.has_next_command);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_PREPARE_KICKOFF_BLUE);
    EXPECT_TRUE(m.msg.has_designated_position);
    m.run_s(1.9);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP); // at least the 2 s grace
    m.run_s(0.2);
    EXPECT_EQ(m.msg.command, +R::COMMAND_PREPARE_KICKOFF_BLUE);
    m.run_s(2.1);
    EXPECT_EQ(m.msg.command, +R::COMMAND_NORMAL_START);
    EXPECT_EQ(m.msg.stage, +R::STAGE_NORMAL_FIRST_HALF);
    EXPECT_LE(m.msg.stage_time_left_us, 300'000'000);
    EXPECT_GE(m.msg.stage_time_left_us, 299'700'000);             // the half's clock runs from NORMAL_START
    EXPECT_GT(m.msg.current_action_time_remaining_us, 9'000'000); // 10 s to take the kick-off
    EXPECT_FALSE(m.in_play());
    m.ball(0.049, 0.0);
    m.step();
    EXPECT_FALSE(m.in_play()); // 0.049 m: not yet
    m.ball(0.051, 0.0);
    m.step();
    EXPECT_TRUE(m.in_play());
    const auto left = m.msg.stage_time_left_us;
    m.run_s(1.0);
    EXPECT_EQ(m.msg.stage_time_left_us, left - 1'000'000);
}

TEST(GameControllerStop, ContinuationWaitsWhileARobotIsWithinHalfAMetreThenTheTimeLimitMovesOn)
{
    MatchScript m;
    m.start();
    m.lineup();
    m.place(Team::Yellow, 3, 0.3, 0.0); // too close to the ball at the centre
    m.ball(0.0, 0.0);
    m.step();
    m.run_s(10.0);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP);
    m.run_s(5.1); // stop_timeout_us = 15 s
    EXPECT_EQ(m.msg.command, +R::COMMAND_PREPARE_KICKOFF_BLUE);
}

TEST(GameControllerKickoff, IllegalPositionsStartAfterThePreparationTimeLimit)
{
    MatchScript m;
    m.start();
    m.lineup();
    m.ball(0.0, 0.0);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_PREPARE_KICKOFF_BLUE, 5.0));
    m.place(Team::Yellow, 3, -0.8, 0.0); // yellow in blue's half
    m.run_s(9.0);
    EXPECT_EQ(m.msg.command, +R::COMMAND_PREPARE_KICKOFF_BLUE);
    m.run_s(1.1);
    EXPECT_EQ(m.msg.command, +R::COMMAND_NORMAL_START);
}

TEST(GameControllerKickoff, KickoffNotTakenWithinTenSecondsGivesTheOtherTeamAFreeKick)
{
    MatchScript m;
    m.start();
    m.lineup();
    m.ball(0.0, 0.0);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_NORMAL_START, 10.0));
    m.run_s(9.9);
    EXPECT_EQ(m.count(+E::TYPE_NO_PROGRESS_IN_GAME), 0);
    m.run_s(0.2);
    ASSERT_EQ(m.count(+E::TYPE_NO_PROGRESS_IN_GAME), 1);
    EXPECT_EQ(m.find(+E::TYPE_NO_PROGRESS_IN_GAME)->by_team, +E::TEAM_BLUE);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
}

TEST(GameControllerStages, TwoHalvesWithHalfTimeChangeEndsAndEndInPostGame)
{
    MatchScript m;
    m.cfg.rules.half_us = 20'000'000;
    m.cfg.rules.half_time_us = 5'000'000;
    m.cfg.rules.no_progress_us = 1'000'000'000;
    m.to_running();
    EXPECT_FALSE(m.msg.blue_team_on_positive_half);
    m.run_s(19.9);
    EXPECT_EQ(m.msg.stage, +R::STAGE_NORMAL_FIRST_HALF);
    m.run_s(0.2);
    EXPECT_EQ(m.msg.stage, +R::STAGE_NORMAL_HALF_TIME);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP); // the robots drive to their new ends
    EXPECT_FALSE(m.msg.has_next_command);
    EXPECT_TRUE(m.msg.blue_team_on_positive_half); // ends changed at the start of the break
    EXPECT_NEAR(static_cast<double>(m.msg.stage_time_left_us), 5e6, 0.2e6);
    m.place(Team::Blue, 0, 4.4, 0.0); // a keeper in the new opponent's area: no foul in a break
    m.run_s(4.9);
    EXPECT_EQ(m.count(+E::TYPE_ATTACKER_TOO_CLOSE_TO_DEFENSE_AREA), 0);
    m.run_s(0.1);
    EXPECT_EQ(m.msg.stage, +R::STAGE_NORMAL_SECOND_HALF_PRE);
    EXPECT_TRUE(m.msg.blue_team_on_positive_half);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_PREPARE_KICKOFF_YELLOW); // the other team kicks off
    m.lineup();
    m.ball(0.0, 0.0);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_NORMAL_START, 10.0));
    EXPECT_EQ(m.msg.stage, +R::STAGE_NORMAL_SECOND_HALF);
    m.ball(0.1, 0.0);
    m.run_s(20.1);
    EXPECT_EQ(m.msg.stage, +R::STAGE_POST_GAME);
    EXPECT_EQ(m.msg.command, +R::COMMAND_HALT);
    EXPECT_TRUE(m.ref->finished());
    EXPECT_EQ(m.ref->controller().halves_played(), 2);
}

TEST(GameControllerStages, TheGameClockStopsInStopUnlessConfiguredToRun)
{
    for (const bool runs : {false, true}) {
        MatchScript m;
        m.cfg.clock_runs_in_stoppages = runs;
        m.to_running();
        blue_puts_ball_out(m);
        ASSERT_EQ(m.msg.command, +R::COMMAND_STOP);
        const auto before = m.msg.stage_time_left_us;
        m.run_s(1.0);
        EXPECT_EQ(m.msg.stage_time_left_us == before, !runs) << runs;
    }
}

TEST(GameControllerStages, ADrawGoesToExtraTimeOnlyWhenAWinnerIsNeeded)
{
    for (const bool need : {false, true}) {
        MatchScript m;
        m.cfg.need_winner = need;
        m.cfg.rules.half_us = 2'000'000;
        m.cfg.rules.half_time_us = 1'000'000;
        m.cfg.rules.no_progress_us = 1'000'000'000;
        m.to_running();
        m.run_s(2.1);
        m.run_s(1.1);
        m.lineup();
        m.ball(0.0, 0.0);
        ASSERT_TRUE(m.run_until_command(+R::COMMAND_NORMAL_START, 10.0));
        m.ball(0.1, 0.0);
        m.run_s(2.2);
        EXPECT_EQ(m.msg.stage, need ? +R::STAGE_EXTRA_TIME_BREAK : +R::STAGE_POST_GAME) << need;
    }
}

TEST(GameControllerCards, ThirdFoulGivesAYellowCardThatExpiresAfter120SecondsOfPlayingTime)
{
    MatchScript m;
    m.cfg.rules.no_progress_us = 1'000'000'000;
    m.to_running();
    blue_crashes(m, 3, 3);
    blue_crashes(m, 4, 4);
    EXPECT_EQ(m.msg.blue.foul_counter, 2);
    EXPECT_EQ(m.msg.blue.yellow_cards, 0);
    blue_crashes(m, 5, 5);
    EXPECT_EQ(m.msg.blue.foul_counter, 3);
    EXPECT_EQ(m.count(+E::TYPE_MULTIPLE_FOULS), 1);
    EXPECT_EQ(m.msg.blue.yellow_cards, 1);
    ASSERT_EQ(m.msg.blue.n_yellow_card_times, 1);
    EXPECT_EQ(m.msg.blue.max_allowed_bots, 5);
    m.place(Team::Blue, 5, -1.0, kHw + 0.2); // taken off: wholly outside the field lines
    m.run_s(60.0);
    ASSERT_EQ(m.msg.blue.n_yellow_card_times, 1);
    EXPECT_NEAR(static_cast<double>(m.msg.blue.yellow_card_times_us[0]), 60e6, 0.5e6);
    EXPECT_EQ(m.count(+E::TYPE_TOO_MANY_ROBOTS), 0);
    m.run_s(60.5);
    EXPECT_EQ(m.msg.blue.n_yellow_card_times, 0);
    EXPECT_EQ(m.msg.blue.max_allowed_bots, 6);
    EXPECT_EQ(m.msg.blue.yellow_cards, 1); // the total stays
    ASSERT_EQ(m.ref->statistics().cards.size(), 1u);
}

TEST(GameControllerCards, ACardedTeamWithAllRobotsOnTheFieldHasTooManyRobots)
{
    MatchScript m;
    m.cfg.rules.no_progress_us = 1'000'000'000;
    m.to_running();
    blue_crashes(m, 3, 3);
    blue_crashes(m, 4, 4);
    blue_crashes(m, 5, 5);
    ASSERT_EQ(m.msg.blue.max_allowed_bots, 5);
    m.run_s(9.8);
    EXPECT_EQ(m.count(+E::TYPE_TOO_MANY_ROBOTS), 0); // the grace to take one off
    m.run_s(0.2);
    ASSERT_EQ(m.count(+E::TYPE_TOO_MANY_ROBOTS), 1);
    const auto *e = m.find(+E::TYPE_TOO_MANY_ROBOTS);
    EXPECT_EQ(e->by_team, +E::TEAM_BLUE);
    EXPECT_EQ(e->num_robots_allowed, 5);
    EXPECT_EQ(e->num_robots_on_field, 6);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
    EXPECT_EQ(m.msg.blue.foul_counter, 3); // an offence, not a foul
    // The restart waits (up to the STOP time limit) for the robot to go; then the grace
    // starts again: no second call the moment play resumes.
    m.ball(m.designated().x(), m.designated().y());
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_DIRECT_FREE_YELLOW, 20.0));
    EXPECT_GT(m.msg.command_timestamp - m.find(+E::TYPE_TOO_MANY_ROBOTS)->utime, 14'000'000);
    m.run_s(9.8);
    EXPECT_EQ(m.count(+E::TYPE_TOO_MANY_ROBOTS), 1);
}

TEST(GameControllerCards, EveryThirdCardGivesThePenaltyKickToTheOpponent)
{
    MatchScript m;
    m.cfg.rules.fouls_per_yellow_card = 1;
    m.cfg.rules.no_progress_us = 1'000'000'000;
    m.to_running();
    blue_crashes(m, 3, 3);
    blue_crashes(m, 4, 4);
    EXPECT_EQ(m.count(+E::TYPE_MULTIPLE_CARDS), 0);
    blue_crashes(m, 5, 5);
    EXPECT_EQ(m.count(+E::TYPE_MULTIPLE_CARDS), 1);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_PREPARE_PENALTY_YELLOW);
}

TEST(GameControllerPlacement, ThePlacingTeamPlacesWithinTheToleranceAndItsFreeKickFollows)
{
    MatchScript m;
    m.to_running();
    blue_puts_ball_out(m);
    m.ball(0.0, 1.0);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_BALL_PLACEMENT_YELLOW, 5.0));
    EXPECT_NEAR(static_cast<double>(m.msg.current_action_time_remaining_us), 30e6, 0.1e6);
    m.run_s(3.0);
    m.ball(1.0 + 0.14, kHw - 0.2); // 0.14 m from the target: within 0.15 m
    m.step(2);
    ASSERT_EQ(m.count(+E::TYPE_PLACEMENT_SUCCEEDED), 1);
    EXPECT_EQ(m.msg.command, +R::COMMAND_DIRECT_FREE_YELLOW);
    const auto &p = m.ref->statistics().placements[team_index(Team::Yellow)];
    EXPECT_EQ(p.attempted, 1);
    EXPECT_EQ(p.succeeded, 1);
    EXPECT_NEAR(p.total_time_s, 3.0, 0.05);
}

TEST(GameControllerPlacement, APlacementUnderWayWhenTheHalfEndsIsCutShortNotFailed)
{
    MatchScript m;
    m.cfg.clock_runs_in_stoppages = true;
    m.cfg.rules.half_us = 12'000'000;
    m.to_running();
    blue_puts_ball_out(m);
    m.ball(0.0, 1.0);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_BALL_PLACEMENT_YELLOW, 5.0));
    ASSERT_LT(m.msg.stage_time_left_us, 30'000'000); // the half ends before the placement's 30 s
    for (int i = 0; i < 3000 && m.msg.stage != +R::STAGE_NORMAL_HALF_TIME; ++i) {
        m.step();
    }
    ASSERT_EQ(m.msg.stage, +R::STAGE_NORMAL_HALF_TIME);
    EXPECT_EQ(m.count(+E::TYPE_PLACEMENT_FAILED), 0);
    const auto &p = m.ref->statistics().placements[team_index(Team::Yellow)];
    EXPECT_EQ(p.attempted, 1);
    EXPECT_EQ(p.succeeded, 0);
    EXPECT_EQ(p.failed, 0);
    EXPECT_EQ(p.cut, 1);
}

TEST(GameControllerPlacement, BallSixteenCentimetresFromTheTargetIsNotPlaced)
{
    MatchScript m;
    m.to_running();
    blue_puts_ball_out(m);
    m.ball(0.0, 1.0);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_BALL_PLACEMENT_YELLOW, 5.0));
    m.ball(1.0 + 0.16, kHw - 0.2);
    m.run_s(1.0);
    EXPECT_EQ(m.count(+E::TYPE_PLACEMENT_SUCCEEDED), 0);
    EXPECT_EQ(m.msg.command, +R::COMMAND_BALL_PLACEMENT_YELLOW);
}

TEST(GameControllerPlacement, FailedPlacementPassesToTheOtherTeamThenTheControllerPlacesTheBall)
{
    MatchScript m;
    m.to_running();
    blue_puts_ball_out(m);
    m.ball(0.0, 1.0);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_BALL_PLACEMENT_YELLOW, 5.0));
    m.run_s(30.1);
    EXPECT_EQ(m.count(+E::TYPE_PLACEMENT_FAILED), 1);
    EXPECT_EQ(m.msg.command, +R::COMMAND_BALL_PLACEMENT_BLUE);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_BLUE); // the failure gives the free kick away
    EXPECT_EQ(m.msg.yellow.ball_placement_failures, 1);
    EXPECT_TRUE(m.ball_moves.empty());
    m.run_s(30.1);
    EXPECT_EQ(m.count(+E::TYPE_PLACEMENT_FAILED), 2);
    ASSERT_EQ(m.ball_moves.size(), 1u);
    const sim_control_t &c = m.ball_moves[0];
    EXPECT_TRUE(c.place_ball);
    EXPECT_EQ(c.n_robots, 0); // the referee never moves a robot
    EXPECT_NEAR(c.ball.x, 1.0, 1e-9);
    EXPECT_NEAR(c.ball.y, kHw - 0.2, 1e-9);
    EXPECT_EQ(m.ref->statistics().auto_placements(), 1);
    // The game goes on with the original restart: yellow's free kick.
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_DIRECT_FREE_YELLOW, 5.0));
}

TEST(GameControllerPlacement, FiveFailuresInARowEndATeamsPlacementsForTheHalf)
{
    MatchScript m;
    m.cfg.rules.placement_time_us = 1'000'000;
    m.to_running();
    for (int i = 0; i < 5; ++i) {
        ASSERT_TRUE(m.msg.yellow.can_place_ball) << i;
        blue_puts_ball_out(m);
        m.ball(0.0, 1.0);
        ASSERT_TRUE(m.run_until_command(+R::COMMAND_BALL_PLACEMENT_YELLOW, 5.0)) << i;
        m.run_s(1.1); // yellow fails
        m.run_s(1.1); // blue fails, the controller places
        ASSERT_TRUE(m.run_until_command(+R::COMMAND_DIRECT_FREE_YELLOW, 20.0)) << i;
        m.ball(1.0, 2.8);
        m.run_s(0.1);
        m.ball(1.2, 2.8); // in play
        m.step();
        ASSERT_TRUE(m.in_play());
    }
    EXPECT_EQ(m.msg.yellow.ball_placement_failures, 5);
    EXPECT_TRUE(m.msg.yellow.ball_placement_failures_reached);
    EXPECT_FALSE(m.msg.yellow.can_place_ball);
}

TEST(GameControllerPlacement, ATeamThatDoesNotPlaceKeepsItsFreeKickAfterTheOtherTeamPlaces)
{
    MatchScript m;
    m.cfg.can_place_ball = {true, false}; // yellow does not place
    m.to_running();
    blue_puts_ball_out(m);
    m.ball(0.0, 1.0);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_BALL_PLACEMENT_BLUE, 5.0));
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
}

TEST(GameControllerNoProgress, BallStillForTenSecondsInRunningPlayStopsForAForceStartThere)
{
    MatchScript m;
    m.to_running();
    m.ball(-1.0, 1.5);
    m.run_s(9.9);
    EXPECT_EQ(m.count(+E::TYPE_NO_PROGRESS_IN_GAME), 0);
    m.run_s(0.2);
    ASSERT_EQ(m.count(+E::TYPE_NO_PROGRESS_IN_GAME), 1);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_FORCE_START);
    EXPECT_NEAR((m.designated() - Eigen::Vector2d(-1.0, 1.5)).norm(), 0.0, 1e-9);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_FORCE_START, 5.0));
    EXPECT_TRUE(m.in_play()); // force start: in play at once
    EXPECT_NEAR(m.ref->statistics().stalled_s, 10.0, 0.1);
}

TEST(GameControllerKeeper, BallTenSecondsInADefenceAreaIsKeeperHeldBall)
{
    MatchScript m;
    m.to_running();
    // The ball moves around inside blue's area (so it is not "no progress").
    for (int i = 0; i < 99; ++i) {
        m.ball(-4.0 + 0.3 * (i % 2), 0.3 * ((i / 2) % 2));
        m.run_s(0.1);
    }
    EXPECT_EQ(m.count(+E::TYPE_KEEPER_HELD_BALL), 0);
    m.run_s(0.2);
    ASSERT_EQ(m.count(+E::TYPE_KEEPER_HELD_BALL), 1);
    EXPECT_EQ(m.find(+E::TYPE_KEEPER_HELD_BALL)->by_team, +E::TEAM_BLUE);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW);
    // The free kick position keeps 1 m from the defence area (front face at x = -3.5).
    EXPECT_GE(m.designated().x(), -3.5 + 1.0 - 1e-9);
    EXPECT_EQ(m.msg.blue.foul_counter, 1);
}

TEST(GameControllerFreeKick, FreeKickNotTakenWithinTenSecondsGoesToTheOtherTeam)
{
    MatchScript m;
    m.to_running();
    blue_puts_ball_out(m);
    m.ball(1.0, kHw - 0.2);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_DIRECT_FREE_YELLOW, 5.0));
    m.run_s(10.1);
    EXPECT_EQ(m.count(+E::TYPE_NO_PROGRESS_IN_GAME), 1);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_BLUE);
}

TEST(GameControllerTimeout, ATimeoutDuringStopUsesTheTeamsTimeoutTimeThenStops)
{
    MatchScript m;
    m.cfg.rules.timeout_time_us = 5'000'000;
    m.cfg.rules.stop_min_us = 10'000'000;
    m.to_running();
    blue_puts_ball_out(m);
    ASSERT_EQ(m.msg.command, +R::COMMAND_STOP);
    ControllerOutput out;
    m.ref->controller().request_timeout(Team::Blue, m.w.t_us, out);
    m.step();
    EXPECT_EQ(m.msg.command, +R::COMMAND_TIMEOUT_BLUE);
    EXPECT_EQ(m.msg.blue.timeouts, 3);
    m.run_s(2.0);
    EXPECT_NEAR(static_cast<double>(m.msg.blue.timeout_time_us), 3e6, 0.05e6);
    m.run_s(3.1);
    EXPECT_EQ(m.msg.command, +R::COMMAND_STOP);
    EXPECT_EQ(m.msg.blue.timeout_time_us, 0);
    EXPECT_EQ(m.msg.next_command, +R::COMMAND_DIRECT_FREE_YELLOW); // the restart is kept
}

TEST(GameControllerMessage, PublishedOnEveryChangeAndAtTenHertz)
{
    MatchScript m;
    m.cfg.rules.no_progress_us = 1'000'000'000;
    m.to_running();
    const std::size_t before = m.published.size();
    m.run_s(5.0);
    EXPECT_NEAR(static_cast<double>(m.published.size() - before), 50.0, 1.0);
    blue_puts_ball_out(m); // a change: published in the same step
    EXPECT_EQ(m.published.back().command, +R::COMMAND_STOP);
}

TEST(GameControllerMessage, GameEventsAreKeptUntilTheGameContinues)
{
    MatchScript m;
    m.to_running();
    blue_puts_ball_out(m);
    EXPECT_GE(m.msg.n_game_events, 1);
    EXPECT_EQ(m.msg.game_events[0].type, +E::TYPE_BALL_LEFT_FIELD_TOUCH_LINE);
    m.ball(1.0, kHw - 0.2);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_DIRECT_FREE_YELLOW, 5.0));
    EXPECT_EQ(m.msg.n_game_events, 0);
}

TEST(GameControllerDeterminism, TheSameGroundTruthGivesTheSameMessagesByteForByte)
{
    auto run = [] {
        MatchScript m;
        m.to_running();
        blue_puts_ball_out(m);
        m.run_s(40.0);
        std::vector<std::uint8_t> bytes;
        for (const auto &p : m.published) {
            std::vector<std::uint8_t> b(static_cast<std::size_t>(p.getEncodedSize()));
            p.encode(b.data(), 0, static_cast<int>(b.size()));
            bytes.insert(bytes.end(), b.begin(), b.end());
        }
        return bytes;
    };
    EXPECT_EQ(run(), run());
}

} // namespace
} // namespace skuba::referee::test

namespace skuba::referee::test {
namespace {

TEST(GameControllerPenalty, PenaltyWaitsForTheKeeperOnItsLineAndTheOthersBehindTheMark)
{
    MatchScript m;
    m.to_running();
    m.ball(-4.0, 0.0);
    m.place(Team::Blue, 2, -4.1, 0.0); // a field player wholly inside its own area touches the ball
    m.step(2);
    ASSERT_EQ(m.msg.next_command, +R::COMMAND_PREPARE_PENALTY_YELLOW);
    const Eigen::Vector2d mark = m.cfg.field.penalty_mark(Side::Left);
    // Everybody but the keeper and the kicker 0.4 m behind the mark, away from the goal.
    for (int i = 1; i < 6; ++i) {
        m.place(Team::Blue, i, mark.x() + 0.5, -2.5 + i);
        m.place(Team::Yellow, i, mark.x() + 0.5, -2.0 + i);
    }
    m.place(Team::Blue, 0, -4.45, 0.0); // the keeper touches its goal line
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_PREPARE_PENALTY_YELLOW, 10.0));
    EXPECT_NEAR((m.w.ball->position.head<2>() - mark).norm(), 0.0, 1e-9); // placed by the referee
    m.place(Team::Yellow, 1, mark.x() + 0.2, 0.3);                        // the kicker may come close
    m.run_s(2.1);
    EXPECT_EQ(m.msg.command, +R::COMMAND_NORMAL_START);
    // A goal from the penalty counts whatever height the ball reached.
    m.place(Team::Blue, 0, -4.45, 0.4);
    m.ball(-3.3, 0.0, 0.25, -3.0, 0.0);
    m.step();
    m.w.ball->position.z() = m.r_ball();
    m.run_s(0.5);
    EXPECT_EQ(m.count(+E::TYPE_INVALID_GOAL), 0);
    EXPECT_EQ(m.msg.yellow.score, 1);
}

TEST(GameControllerPenalty, KeeperOffItsLineDelaysTheStartToTheTimeLimit)
{
    MatchScript m;
    m.to_running();
    m.ball(-4.0, 0.0);
    m.place(Team::Blue, 2, -4.1, 0.0);
    m.step(2);
    const Eigen::Vector2d mark = m.cfg.field.penalty_mark(Side::Left);
    for (int i = 1; i < 6; ++i) {
        m.place(Team::Blue, i, mark.x() + 0.5, -2.5 + i);
        m.place(Team::Yellow, i, mark.x() + 0.5, -2.0 + i);
    }
    m.place(Team::Blue, 0, -4.35, 0.0); // 0.15 m off the line
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_PREPARE_PENALTY_YELLOW, 10.0));
    m.run_s(9.5);
    EXPECT_EQ(m.msg.command, +R::COMMAND_PREPARE_PENALTY_YELLOW);
    m.run_s(0.6);
    EXPECT_EQ(m.msg.command, +R::COMMAND_NORMAL_START);
}

TEST(GameControllerShootout, ADrawAfterExtraTimeIsDecidedByPenaltiesThenPostGame)
{
    MatchScript m;
    m.cfg.need_winner = true;
    m.cfg.rules.half_us = 2'000'000;
    m.cfg.rules.half_time_us = 1'000'000;
    m.cfg.rules.extra_break_us = 1'000'000;
    m.cfg.rules.extra_half_us = 2'000'000;
    m.cfg.rules.extra_half_time_us = 1'000'000;
    m.cfg.rules.shootout_break_us = 1'000'000;
    m.cfg.rules.shootout_kicks = 1;
    m.cfg.rules.no_progress_us = 1'000'000'000;
    m.to_running();
    for (int half = 0; half < 3; ++half) { // to the end of the extra second half
        m.run_s(2.1);
        m.run_s(1.1);
        m.lineup();
        m.ball(0.0, 0.0);
        ASSERT_TRUE(m.run_until_command(+R::COMMAND_NORMAL_START, 20.0)) << half;
        m.ball(0.1, 0.0);
    }
    m.run_s(2.2);
    EXPECT_EQ(m.msg.stage, +R::STAGE_PENALTY_SHOOTOUT_BREAK);
    m.run_s(1.1);
    EXPECT_EQ(m.msg.stage, +R::STAGE_PENALTY_SHOOTOUT);
    // Blue's attempt is not taken in time; yellow scores.
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_PREPARE_PENALTY_BLUE, 20.0));
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_PREPARE_PENALTY_YELLOW, 40.0));
    EXPECT_EQ(m.count(+E::TYPE_PENALTY_KICK_FAILED), 1);
    ASSERT_TRUE(m.run_until_command(+R::COMMAND_NORMAL_START, 20.0));
    const bool blue_right = m.msg.blue_team_on_positive_half;
    const double gx = blue_right ? 4.3 : -4.3;
    m.ball(gx, 0.0, -1, blue_right ? 3.0 : -3.0, 0.0);
    m.run_s(0.2);
    EXPECT_EQ(m.msg.stage, +R::STAGE_POST_GAME);
    EXPECT_EQ(m.ref->controller().shootout_goals()[team_index(Team::Yellow)], 1);
    EXPECT_EQ(m.ref->controller().shootout_goals()[team_index(Team::Blue)], 0);
    EXPECT_EQ(m.msg.yellow.score, 0); // the shoot-out is not in the score
}

} // namespace
} // namespace skuba::referee::test
