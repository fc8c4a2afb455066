// Whole matches in one process (the code of skuba-match): the simulator with twelve
// firmware instances in the loop, the referee, and skuba-ai for both teams, with the
// halves shortened. What a match must be: both halves played, every ball-out followed by
// a placement or a free kick, the summary's score the referee's, and nothing teleported.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "common/channels.hpp"
#include "match/match.hpp"
#include "skuba/game_event_t.hpp"
#include "skuba/ground_truth_t.hpp"
#include "skuba/referee_t.hpp"

namespace skuba::match {
namespace {

MatchOptions short_match(std::uint64_t seed, const std::string &log)
{
    MatchOptions o;
    o.sim.world.seed = seed;
    o.sim.radio.loss_probability = 0.01;
    o.sim.camera.drop_probability = 0.01;
    o.sim.camera.latency_s = 0.02;
    o.referee.rules.half_us = 30'000'000;     // 30 s halves
    o.referee.rules.half_time_us = 2'000'000; // 2 s break
    o.log = log;
    return o;
}

// Speed bound between two ground-truth samples: no robot of the league's mass and motors
// covers more than 6 m/s (the fastest SSL robots reach about 4 m/s), plus a collision's
// worth of push (0.05 m) per sample.
constexpr double kMaxRobotSpeed_m_s = 6.0;
constexpr double kPushSlack_m = 0.05;

struct LogFacts {
    std::vector<skuba::referee_t> referee;
    double max_robot_jump_m = 0.0; // beyond the speed bound
    int ground_truth = 0;
};

LogFacts read_log(const std::string &path)
{
    LogFacts facts;
    lcm::LogFile log(path, "r");
    EXPECT_TRUE(log.good());
    std::map<int, std::array<double, 3>> last; // key team*100+id -> x, y, t
    for (const lcm::LogEvent *e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
        if (e->channel == channel::kReferee) {
            skuba::referee_t m;
            if (m.decode(e->data, 0, e->datalen) >= 0) {
                facts.referee.push_back(m);
            }
        } else if (e->channel == channel::kGroundTruth) {
            skuba::ground_truth_t g;
            if (g.decode(e->data, 0, e->datalen) < 0) {
                continue;
            }
            ++facts.ground_truth;
            const double t = static_cast<double>(g.utime) * 1e-6;
            for (const auto &r : g.robots) {
                const int key = r.team * 100 + r.robot_id;
                const auto it = last.find(key);
                if (it != last.end()) {
                    const double dt = t - it->second[2];
                    const double moved = std::hypot(r.x - it->second[0], r.y - it->second[1]);
                    facts.max_robot_jump_m =
                        std::max(facts.max_robot_jump_m, moved - (kMaxRobotSpeed_m_s * dt + kPushSlack_m));
                }
                last[key] = {r.x, r.y, t};
            }
        }
    }
    return facts;
}

bool is_placement(int c)
{
    return c == referee_t::COMMAND_BALL_PLACEMENT_BLUE || c == referee_t::COMMAND_BALL_PLACEMENT_YELLOW;
}

bool is_free_kick(int c)
{
    return c == referee_t::COMMAND_DIRECT_FREE_BLUE || c == referee_t::COMMAND_DIRECT_FREE_YELLOW ||
           c == referee_t::COMMAND_INDIRECT_FREE_BLUE || c == referee_t::COMMAND_INDIRECT_FREE_YELLOW;
}

TEST(HilMatch, TwoShortHalvesArePlayedAndEveryBallOutIsFollowedByAPlacementOrAFreeKickWithoutTeleports)
{
    for (std::uint64_t seed : {1u, 2u}) {
        const std::string log = ::testing::TempDir() + "hil_match_" + std::to_string(seed) + ".lcmlog";
        int score_blue = 0;
        int score_yellow = 0;
        int halves = 0;
        {
            Match m(short_match(seed, log));
            m.run();
            EXPECT_FALSE(m.capped()) << "seed " << seed;
            const referee::MatchStatistics &st = m.referee().statistics();
            score_blue = st.score[0];
            score_yellow = st.score[1];
            halves = st.halves_played;
            EXPECT_EQ(static_cast<int>(m.referee().last_message().stage),
                      static_cast<int>(referee_t::STAGE_POST_GAME))
                << "seed " << seed;
        } // closes the log
        EXPECT_EQ(halves, 2) << "seed " << seed;
        const LogFacts f = read_log(log);
        ASSERT_FALSE(f.referee.empty());
        ASSERT_GT(f.ground_truth, 100);
        // The summary's score is the referee's, as published.
        EXPECT_EQ(f.referee.back().blue.score, score_blue) << "seed " << seed;
        EXPECT_EQ(f.referee.back().yellow.score, score_yellow) << "seed " << seed;
        // Both halves were played: the stages went through the second half to post game.
        bool second_half = false;
        for (const auto &m : f.referee) {
            second_half = second_half || m.stage == referee_t::STAGE_NORMAL_SECOND_HALF;
        }
        EXPECT_TRUE(second_half) << "seed " << seed;
        // Every ball-out: the next restart the controller issues is a placement or a free kick.
        // (A message repeats its events until play resumes: each event once, by its time.)
        int ball_outs = 0;
        std::set<std::int64_t> seen;
        for (std::size_t i = 0; i + 1 < f.referee.size(); ++i) {
            for (const auto &e : f.referee[i].game_events) {
                if ((e.type != game_event_t::TYPE_BALL_LEFT_FIELD_TOUCH_LINE &&
                     e.type != game_event_t::TYPE_BALL_LEFT_FIELD_GOAL_LINE) ||
                    !seen.insert(e.utime).second) {
                    continue;
                }
                ++ball_outs;
                // A ball out in the last moments of a half is followed by the half's end (the
                // next half starts with a kick-off): no restart is due then.
                bool restarted = false;
                bool half_ended = false;
                for (std::size_t j = i + 1; j < f.referee.size() && !restarted && !half_ended; ++j) {
                    half_ended = f.referee[j].stage != f.referee[i].stage;
                    restarted = !half_ended &&
                                (is_placement(f.referee[j].command) || is_free_kick(f.referee[j].command));
                }
                EXPECT_TRUE(restarted || half_ended)
                    << "seed " << seed << ": ball out at " << e.utime << " us";
                break; // one check per message
            }
        }
        std::printf("seed %llu: %d ball-outs, score %d:%d\n", static_cast<unsigned long long>(seed),
                    ball_outs, score_blue, score_yellow);
        // Nothing teleported: no robot moved faster than a robot can between two samples.
        EXPECT_LE(f.max_robot_jump_m, 0.0) << "seed " << seed;
        std::remove(log.c_str());
    }
}

TEST(HilMatch, TheSameSeedGivesTheSameSummary)
{
    MatchOptions o = short_match(3, "");
    o.referee.rules.half_us = 5'000'000;
    std::string first;
    for (int run = 0; run < 2; ++run) {
        Match m(o);
        m.run();
        std::string s = m.summary_json();
        // wall time and the real-time factor are the only figures that may differ
        for (const char *key : {"\"wall_s\"", "\"real_time_factor\""}) {
            const auto at = s.find(key);
            ASSERT_NE(at, std::string::npos) << key;
            const auto end = s.find_first_of(",}", at);
            s.erase(at, end - at);
        }
        if (run == 0) {
            first = s;
        } else {
            EXPECT_EQ(s, first);
        }
    }
}

} // namespace
} // namespace skuba::match
