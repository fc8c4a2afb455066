#include <gtest/gtest.h>

#include "host_ai/strategy/game_state.hpp"

namespace skuba::ai {
namespace {

void send(GameStateTracker &g, RefereeCommand c, int32_t counter)
{
    g.on_referee(static_cast<int8_t>(c), counter, Eigen::Vector2d(1.0, -0.5), 0);
}

TEST(GameState, KickoffForUsBecomesRunningOnceTheBallMoves5cm)
{
    GameStateTracker g(Team::Yellow);
    send(g, RefereeCommand::PrepareKickoffYellow, 1);
    EXPECT_EQ(g.state().play, Play::KickoffPrepare);
    EXPECT_TRUE(g.state().ours);
    send(g, RefereeCommand::NormalStart, 2);
    EXPECT_EQ(g.state().play, Play::Kickoff);
    g.on_ball({0.0, 0.0});
    g.on_ball({0.04, 0.0});
    EXPECT_EQ(g.state().play, Play::Kickoff);
    g.on_ball({0.051, 0.0});
    EXPECT_EQ(g.state().play, Play::Running);
}

// Seen in a match: the placed ball crept 0.048 m on after the free kick was given; both
// AIs read it as in play (0.05 m), the referee did not, and the defender closed in.
TEST(GameState, TheirFreeKickIsInPlayForUsOnlyOnceTheBallMoved8cm)
{
    GameStateTracker g(Team::Yellow);
    send(g, RefereeCommand::DirectFreeBlue, 1);
    EXPECT_EQ(g.state().play, Play::FreeKick);
    EXPECT_FALSE(g.state().ours);
    g.on_ball({1.0, 0.0});
    g.on_ball({1.06, 0.0});
    EXPECT_EQ(g.state().play, Play::FreeKick);
    g.on_ball({1.081, 0.0});
    EXPECT_EQ(g.state().play, Play::Running);
}

TEST(GameState, CommandsNameTheirTeamFromOurColour)
{
    GameStateTracker blue(Team::Blue);
    send(blue, RefereeCommand::PrepareKickoffYellow, 1);
    EXPECT_FALSE(blue.state().ours);
    send(blue, RefereeCommand::IndirectFreeBlue, 2);
    EXPECT_EQ(blue.state().play, Play::FreeKick);
    EXPECT_TRUE(blue.state().ours);
    EXPECT_TRUE(blue.state().indirect);
    send(blue, RefereeCommand::BallPlacementYellow, 3);
    EXPECT_EQ(blue.state().play, Play::BallPlacement);
    EXPECT_FALSE(blue.state().ours);
    EXPECT_DOUBLE_EQ(blue.state().placement_target_m.x(), 1.0);
}

TEST(GameState, ARepeatedCommandCounterIsNotANewCommand)
{
    GameStateTracker g(Team::Blue);
    send(g, RefereeCommand::PreparePenaltyBlue, 7);
    send(g, RefereeCommand::NormalStart, 8);
    EXPECT_EQ(g.state().play, Play::Penalty);
    send(g, RefereeCommand::NormalStart, 8); // the same message again
    EXPECT_EQ(g.state().play, Play::Penalty);
    send(g, RefereeCommand::Halt, 9);
    EXPECT_EQ(g.state().play, Play::Halt);
    send(g, RefereeCommand::ForceStart, 10);
    EXPECT_EQ(g.state().play, Play::Running);
}

TEST(GameState, AnUnknownCommandMeansStop)
{
    GameStateTracker g(Team::Blue);
    g.on_referee(99, 1, Eigen::Vector2d::Zero(), 0);
    EXPECT_EQ(g.state().play, Play::Stop);
}

TEST(GameState, ABallRelocated3mToTheKickPointIsNoKickButMoving5cmFromThereIs)
{
    // The controller puts the ball at the kick point as the free kick starts; the first
    // frame still shows it where it was. A jump of 3 m between 60 Hz frames is no kick
    // (a 6.5 m/s ball moves 0.11 m per frame).
    GameStateTracker g(Team::Blue);
    g.set_relocation_jump_m(0.5);
    send(g, RefereeCommand::DirectFreeYellow, 1);
    EXPECT_EQ(g.state().play, Play::FreeKick);
    EXPECT_FALSE(g.state().ours);
    g.on_ball({4.76, 0.07});
    g.on_ball({3.50, -2.80});
    g.on_ball({3.50, -2.80});
    EXPECT_EQ(g.state().play, Play::FreeKick);
    g.on_ball({3.54, -2.80});
    EXPECT_EQ(g.state().play, Play::FreeKick);
    g.on_ball({3.60, -2.80}); // kicked: 0.1 m in one frame
    EXPECT_EQ(g.state().play, Play::Running);
}

TEST(GameState, WithoutTheRelocationCheckTheFirstBallSeenIsTheReference)
{
    // The fixed baseline (--policy simple) keeps its reading of the referee.
    GameStateTracker g(Team::Blue);
    send(g, RefereeCommand::DirectFreeYellow, 1);
    g.on_ball({4.76, 0.07});
    g.on_ball({3.50, -2.80});
    EXPECT_EQ(g.state().play, Play::Running);
}

} // namespace
} // namespace skuba::ai
