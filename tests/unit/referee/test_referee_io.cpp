// The referee's edges: hostile ground truth counted and dropped, the node on a memq://
// bus, the summary JSON, the options, and the rules table against docs/referee.md.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "common/channels.hpp"
#include "lcm_types/bus/bus.hpp"
#include "match_script.hpp"
#include "referee/geometry.hpp"
#include "referee/referee_node.hpp"
#include "referee/referee_options.hpp"
#include "skuba/ground_truth_t.hpp"

namespace skuba::referee::test {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

sim_robot_state_t robot_state(int team, int id, double x, double y)
{
    sim_robot_state_t r{};
    r.team = static_cast<int8_t>(team);
    r.robot_id = static_cast<int8_t>(id);
    r.x = x;
    r.y = y;
    return r;
}

ground_truth_t truth(std::int64_t t_us, double bx, double by)
{
    ground_truth_t g{};
    g.utime = t_us;
    g.ball_x = bx;
    g.ball_y = by;
    g.ball_z = 0.0215;
    for (int i = 0; i < 6; ++i) {
        g.robots.push_back(robot_state(0, i, i == 0 ? -4.4 : -2.0, i == 0 ? 0.0 : -2.5 + i));
        g.robots.push_back(robot_state(1, i, i == 0 ? 4.4 : 2.0, i == 0 ? 0.0 : -2.5 + i));
    }
    g.n_robots = static_cast<int16_t>(g.robots.size());
    return g;
}

TEST(RefereeInput, HostileRobotsAndBallsAreCountedAndDropped)
{
    GroundTruthSource src;
    ground_truth_t g = truth(1000, 0.0, 0.0);
    g.robots.push_back(robot_state(0, 16, 0.0, 0.0)); // id out of range
    g.robots.push_back(robot_state(0, -1, 0.0, 0.0)); // negative id
    g.robots.push_back(robot_state(2, 3, 0.0, 0.0));  // no such team
    g.robots.push_back(robot_state(1, 3, kNaN, 0.0)); // NaN position
    g.robots.push_back(robot_state(1, 2, 1.0, 1.0));  // the same robot twice
    g.robots.back().vx = std::numeric_limits<double>::infinity();
    g.robots.push_back(robot_state(0, 1, 1.0, 1.0)); // a duplicate id
    g.n_robots = static_cast<int16_t>(g.robots.size());
    g.ball_x = kNaN;
    const auto w = src.convert(g);
    ASSERT_TRUE(w);
    EXPECT_EQ(w->robots.size(), 12u);
    EXPECT_FALSE(w->ball);
    EXPECT_EQ(src.counters().robots_dropped, 6u);
    EXPECT_EQ(src.counters().balls_dropped, 1u);
}

TEST(RefereeInput, MessagesWithBadCountsOrTimeGoingBackAreDropped)
{
    GroundTruthSource src;
    ASSERT_TRUE(src.convert(truth(2000, 0.0, 0.0)));
    ground_truth_t neg = truth(3000, 0.0, 0.0);
    neg.n_robots = -4;
    EXPECT_FALSE(src.convert(neg));
    ground_truth_t mismatch = truth(3000, 0.0, 0.0);
    mismatch.n_robots = 3;
    EXPECT_FALSE(src.convert(mismatch));
    EXPECT_FALSE(src.convert(truth(2000, 0.0, 0.0))); // not after the previous one
    EXPECT_FALSE(src.convert(truth(1000, 0.0, 0.0)));
    EXPECT_TRUE(src.convert(truth(4000, 0.0, 0.0)));
    EXPECT_EQ(src.counters().frames, 6u);
    EXPECT_EQ(src.counters().frames_dropped, 4u);
}

TEST(RefereeInput, SnapshotsGoingBackInTimeAreDroppedByTheCore)
{
    MatchScript m;
    m.to_running();
    const std::int32_t counter = m.msg.command_counter;
    WorldSnapshot old = m.w;
    old.t_us -= 5'000'000;
    const RefereeOutput out = m.ref->step(old);
    EXPECT_FALSE(out.publish);
    EXPECT_EQ(m.ref->snapshots_dropped(), 1u);
    EXPECT_EQ(out.message.command_counter, counter);
}

TEST(RefereeInput, TheCoreDropsRobotsWithBadIdsAndNonFiniteNumbersFedToItDirectly)
{
    MatchScript m;
    m.to_running();
    RobotState bad;
    bad.team = Team::Blue;
    bad.id = 40;
    m.w.robots.push_back(bad);
    bad.id = -3;
    m.w.robots.push_back(bad);
    bad.id = 7;
    bad.position = {kNaN, 0.0};
    m.w.robots.push_back(bad);
    bad.team = static_cast<Team>(5);
    bad.position = {0.0, 0.0};
    m.w.robots.push_back(bad);
    m.step(3);
    EXPECT_EQ(m.ref->robots_dropped(), 12u);
    m.w.ball->position.x() = kNaN;
    m.step();
    EXPECT_EQ(m.ref->balls_dropped(), 1u);
    EXPECT_TRUE(m.in_play());
}

TEST(RefereeInput, AMissingBallStopsNothingAndIsPlacedAfterTheStopTimeLimit)
{
    MatchScript m;
    m.to_running();
    m.ball(1.0, 2.9, -1, 0.0, 1.0);
    m.run_s(0.3);
    ASSERT_EQ(m.msg.command, +R::COMMAND_STOP);
    m.w.ball.reset(); // nobody sees the ball
    m.run_s(16.0);
    EXPECT_TRUE(m.ball_moves.empty());
    m.run_s(1.5);
    EXPECT_EQ(m.ball_moves.size(), 1u);
    EXPECT_TRUE(m.w.ball);
}

TEST(RefereeNodeBus, OnAMemqBusItPublishesTheRefereeAtTenHertzAndEventsAsRaised)
{
    Bus bus("memq://");
    RefereeConfig cfg;
    RefereeNode node(cfg, bus);
    int referee_msgs = 0;
    int events = 0;
    int sim_controls = 0;
    bus.subscribe<referee_t>(channel::kReferee, [&](const referee_t &) { ++referee_msgs; });
    bus.subscribe<game_event_t>(channel::kGameEvents, [&](const game_event_t &) { ++events; });
    bus.subscribe<sim_control_t>(channel::kSimControl, [&](const sim_control_t &c) {
        ++sim_controls;
        EXPECT_EQ(c.n_robots, 0);
    });
    // 10 s of ground truth at 100 Hz, the ball leaving over a touch line at 6 s.
    for (int i = 1; i <= 1000; ++i) {
        const std::int64_t t = 1'000'000 + i * 10'000;
        const double by = i < 600 ? 0.0 : 3.2;
        bus.publish(channel::kGroundTruth, truth(t, 0.1 * (i > 450), by));
        bus.publish_raw(channel::kGroundTruth, "garbage", 7); // undecodable: counted by the bus
        bus.handle_ready();
    }
    bus.handle_ready();
    EXPECT_EQ(node.counters().ground_truth, 1000u);
    EXPECT_GE(referee_msgs, 100);
    EXPECT_LE(referee_msgs, 120);
    EXPECT_GE(events, 1);
    EXPECT_EQ(bus.undecodable(), 1000u);
    // Nobody touched it: a force start at the throw-in position, the teams placing in turn.
    EXPECT_EQ(node.last_message().command, +R::COMMAND_BALL_PLACEMENT_BLUE);
    EXPECT_EQ(node.last_message().next_command, +R::COMMAND_FORCE_START);
    EXPECT_EQ(sim_controls, 0);
}

TEST(RefereeSummary, TheSummaryJsonHasEveryDocumentedKey)
{
    MatchScript m;
    m.to_running();
    m.run_s(12.0);
    const std::string json = summary_json(m.ref->statistics(), {{"seed", "7"}});
    for (const char *key : {"\"schema_version\": 1", "\"seed\": 7", "\"halves_played\"", "\"simulated_s\"",
                            "\"running_s\"", "\"stalled_s\"", "\"score\"", "\"goals\"", "\"shots\"",
                            "\"possession\"", "\"events\"", "\"fouls\"", "\"cards\"", "\"placements\"",
                            "\"auto_placements\"", "\"referee_input\"", "\"NO_PROGRESS_IN_GAME\""}) {
        EXPECT_NE(json.find(key), std::string::npos) << key;
    }
    int depth = 0;
    for (char c : json) {
        depth += (c == '{' || c == '[') - (c == '}' || c == ']');
        ASSERT_GE(depth, 0);
    }
    EXPECT_EQ(depth, 0);
}

TEST(RefereeOptions, WrongValuesNameTheOptionAndTheAllowedRange)
{
    std::string err;
    EXPECT_FALSE(parse_referee_options({"--half-s", "0"}, err));
    EXPECT_NE(err.find("--half-s"), std::string::npos);
    EXPECT_NE(err.find("1 .. 3600"), std::string::npos);
    EXPECT_FALSE(parse_referee_options({"--half-time-s", "-1"}, err));
    EXPECT_NE(err.find("--half-time-s"), std::string::npos);
    EXPECT_FALSE(parse_referee_options({"--goalie-blue", "16"}, err));
    EXPECT_NE(err.find("0 .. 15"), std::string::npos);
    EXPECT_FALSE(parse_referee_options({"--kickoff", "green"}, err));
    EXPECT_NE(err.find("--kickoff"), std::string::npos);
    EXPECT_FALSE(parse_referee_options({"--lcm-url", "tcp://x"}, err));
    EXPECT_FALSE(parse_referee_options({"--half-s"}, err));
    EXPECT_NE(err.find("needs a value"), std::string::npos);
    EXPECT_FALSE(parse_referee_options({"--seed", "1"}, err));
    const auto ok =
        parse_referee_options({"--half-s", "60", "--half-time-s", "10", "--lcm-url", "memq://"}, err);
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->config.rules.half_us, 60'000'000);
    EXPECT_EQ(ok->config.rules.half_time_us, 10'000'000);
    EXPECT_EQ(ok->lcm_url, "memq://");
}

TEST(RefereeConfigCheck, ValidateNamesTheFirstBadValue)
{
    RefereeConfig c;
    EXPECT_EQ(c.validate(), "");
    c.rules.max_robots = 0;
    EXPECT_NE(c.validate().find("max_robots"), std::string::npos);
}

TEST(RefereeGeometry, FreeKickPositionsKeepTwentyCentimetresFromLinesAndOneMetreFromDefenceAreas)
{
    const FieldGeometry f;
    const Rules r;
    EXPECT_TRUE(closest_valid_free_kick_position({4.4, 0.0}, f, r).isApprox(Eigen::Vector2d(2.5, 0.0)));
    EXPECT_TRUE(closest_valid_free_kick_position({-4.4, 0.9}, f, r).isApprox(Eigen::Vector2d(-4.3, 2.0)));
    EXPECT_TRUE(closest_valid_free_kick_position({0.0, 3.5}, f, r).isApprox(Eigen::Vector2d(0.0, 2.8)));
    const Eigen::Vector2d corner = closest_valid_free_kick_position({-3.0, 1.2}, f, r);
    EXPECT_NEAR(f.distance_to_defense_area(corner, Side::Left), 1.0, 1e-9);
}

TEST(RefereeRulesTable, EveryNumberOfTheCodeTableIsInDocsRefereeMd)
{
    std::ifstream doc(SKUBA_SOURCE_DIR "/docs/referee.md");
    ASSERT_TRUE(doc) << "docs/referee.md";
    std::stringstream ss;
    ss << doc.rdbuf();
    const std::string text = ss.str();
    for (const RuleRow &row : rule_rows(Rules{})) {
        // A row of the numbers table: | `name` | value unit | section | held by |
        const std::string key = "\n| `" + row.name + "` |";
        std::ostringstream v;
        v << row.value;
        const std::string cell = "| " + v.str() + " " + row.unit + " |";
        bool found = false;
        for (auto at = text.find(key); at != std::string::npos && !found; at = text.find(key, at + 1)) {
            const std::string line = text.substr(at + 1, text.find('\n', at + 1) - at - 1);
            found = line.find(cell) == key.size() - 2;
        }
        EXPECT_TRUE(found) << row.name << " " << cell;
    }
}

} // namespace
} // namespace skuba::referee::test
