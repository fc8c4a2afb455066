// skuba-sim with skuba-ai for one team, in one process over memq (the code of
// skuba-match): the firmware of six robots in the loop, the game controller's kick-off,
// the AI's whole chain from vision to radio frames.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lcm_types/bus/bus.hpp"
#include "sim/fil/simulation.hpp"
#include "host_ai/app/team_ai.hpp"

namespace skuba::sim {
namespace {

struct Match {
    explicit Match(std::uint64_t seed, double ready_s = 2.0) : bus("memq://")
    {
        SimulationConfig cfg;
        cfg.game.ready_s = ready_s;
        cfg.robots_blue = 6;
        cfg.robots_yellow = 0;
        cfg.world.seed = seed;
        cfg.radio.loss_probability = 0.01;
        cfg.camera.drop_probability = 0.01;
        cfg.camera.latency_s = 0.02;
        sim = std::make_unique<Simulation>(cfg, bus);
        ai::TeamConfig tc;
        tc.team = skuba::Team::Blue;
        tc.side_from_referee = true;
        tc.errt_seed = seed;
        team = std::make_unique<ai::TeamAI>(tc, bus);
        sim->add_task("ai", clocks_per_period(60), [this](int64_t) { team->frame(sim->now_s()); });
    }
    Bus bus;
    std::unique_ptr<Simulation> sim;
    std::unique_ptr<ai::TeamAI> team;
};

TEST(HilMatch, WithinA4sKickoffPreparationEveryRobotSettlesInItsOwnHalfOutsideTheCentreCircle)
{
    Match m(1, 4.0);
    // The formation the game controller starts from is deliberately not the kick-off
    // formation: every robot has to move.
    m.sim->advance(0.05);
    for (auto &r : m.sim->robots()) {
        m.sim->world().place_robot(r.index(), Pose2d{-3.0 + 0.4 * r.index(), 2.0, 0.0});
    }
    m.sim->advance(3.4);
    std::vector<RobotState> before;
    for (auto &r : m.sim->robots()) {
        before.push_back(m.sim->world().robot_state(r.index()));
    }
    m.sim->advance(0.5); // NORMAL_START comes at 4.0 s
    ASSERT_EQ(m.sim->referee().command, static_cast<int>(skuba::referee_t::COMMAND_PREPARE_KICKOFF_BLUE));
    int inside_circle = 0;
    for (auto &r : m.sim->robots()) {
        const RobotState s = m.sim->world().robot_state(r.index());
        EXPECT_LT(s.pose.x_m, 0.0) << "robot " << s.id; // blue's own half is x < 0
        if (std::hypot(s.pose.x_m, s.pose.y_m) < 0.5 + 0.09) {
            ++inside_circle; // only our kicker may be inside the circle
        }
        // Arrived: over the last half second it moved less than 8 cm (it holds its spot
        // against vision noise and latency).
        const RobotState &b = before[r.index()];
        EXPECT_LT(std::hypot(s.pose.x_m - b.pose.x_m, s.pose.y_m - b.pose.y_m), 0.08) << "robot " << s.id;
    }
    EXPECT_LE(inside_circle, 1);
    EXPECT_GT(m.team->counters().commands_sent, 6u * 200u);
}

TEST(HilMatch, WithNoOpponentsTheAttackerScoresWithin10sOfTheKickoffOnEachOfFiveSeeds)
{
    for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) { // seed 4 misses first and scores on the retry
        Match m(seed);
        while (m.sim->now_s() < 12.0 && m.sim->stats().goals.empty()) {
            m.sim->advance(0.1);
        }
        const SimulationStats s = m.sim->stats();
        ASSERT_FALSE(s.goals.empty()) << "seed " << seed;
        EXPECT_EQ(s.goals.front().scored_by, Team::Blue);
        EXPECT_LT(s.goals.front().time_s - 2.0, 10.0) << "seed " << seed; // NORMAL_START at 2 s
        // The robots answered: feedback frames came back for most commands.
        const ai::TeamCounters &c = m.team->counters();
        EXPECT_GT(c.feedback_frames, c.commands_sent * 9 / 10) << "seed " << seed;
    }
}

} // namespace
} // namespace skuba::sim
