// --threads N: the robots' firmware ticks, FPGA models and motor plants run on a pool
// between physics steps, and in a match the two AIs' frames side by side; the run must
// not depend on N. A 6-versus-6 world with every firmware in the loop, noise on, every
// robot driving a changing figure with half the dribblers on and one kick, logged as LCM
// events: the logs for 1, 2 and 4 threads are byte-identical (their hashes and sizes
// match). Then the same for the start of a match with both AIs (skuba-match's code):
// the full logs and the summaries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "common/channels.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "lcm_types/bus/bus.hpp"
#include "match/match.hpp"
#include "sim/fil/simulation.hpp"
#include "skuba/ai_debug_t.hpp"
#include "skuba/ground_truth_t.hpp"

namespace skuba::sim {
namespace {

struct LogDigest {
    std::uint64_t fnv1a = 0;
    std::size_t bytes = 0;
};

LogDigest digest(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LogDigest d;
    d.bytes = bytes.size();
    d.fnv1a = 0xcbf29ce484222325ull;
    for (char b : bytes) {
        d.fnv1a = (d.fnv1a ^ static_cast<std::uint8_t>(b)) * 0x100000001b3ull;
    }
    return d;
}

LogDigest run_logged(int threads)
{
    const std::string path = ::testing::TempDir() + "skuba_threads_" + std::to_string(threads) + ".lcmlog";
    {
        SimulationConfig cfg; // default realism: vision noise and drops, ADC noise, radio latency
        cfg.radio.loss_probability = 0.05;
        cfg.threads = threads;
        Bus bus("memq://");
        bus.open_log(path);
        Simulation sim(cfg, bus);
        sim.world().place_ball({-0.5, 0.0, sim.world().config().ball.radius_m});
        ai::RadioLink blue(0), yellow(1);
        sim.add_task("commands", clocks_per_period(60), [&](int64_t) {
            const double t = sim.now_s();
            for (int team = 0; team < 2; ++team) {
                for (int id = 0; id < 6; ++id) {
                    ai::RadioCommand c;
                    c.robot_id = id;
                    const double phase = 0.7 * id + 2.1 * team;
                    c.vx_m_s = 1.2 * std::sin(0.8 * t + phase);
                    c.vy_m_s = 0.6 * std::cos(0.5 * t + phase);
                    c.omega_rad_s = 1.5 * std::sin(0.3 * t + phase);
                    c.dribbler_rpm = id % 2 ? 6000.0 : 0.0;
                    if (id == 0 && t > 1.0) { // kicks whenever the ball reaches the breakbeam
                        c.kick = KickKind::Flat;
                        c.kick_power = 0.5;
                    }
                    bus.set_time(sim.now_us());
                    bus.publish(channel::radio_command(team ? Team::Yellow : Team::Blue),
                                (team ? yellow : blue).encode(c, sim.now_us()));
                }
            }
        });
        sim.advance(2.0);
    }
    const LogDigest d = digest(path);
    std::remove(path.c_str());
    std::printf("threads %d: log of %zu bytes, FNV-1a %016llx\n", threads, d.bytes,
                static_cast<unsigned long long>(d.fnv1a));
    return d;
}

TEST(HilThreads, LogsOf2SecondsOf6v6WithFirmwareAreByteIdenticalFor1And2And4Threads)
{
    const LogDigest one = run_logged(1);
    ASSERT_GT(one.bytes, 100000u); // vision, ground truth, radio in both directions
    for (int n : {2, 4}) {
        const LogDigest d = run_logged(n);
        EXPECT_EQ(d.bytes, one.bytes) << n << " threads";
        EXPECT_EQ(d.fnv1a, one.fnv1a) << n << " threads";
    }
}

struct MatchRun {
    LogDigest log;
    std::string summary;             // less its wall-clock fields
    std::uint64_t ai_frames = 0;     // ai_debug_t messages, both teams
    std::uint64_t kick_requests = 0; // robot-frames the AIs asked to kick
    double max_ball_speed_m_s = 0.0; // ground truth
};

// The first simulated seconds of a seeded 6v6 match with both AIs (the kick-off played),
// every message of every channel logged.
MatchRun run_match(int threads, double seconds)
{
    const std::string path =
        ::testing::TempDir() + "skuba_match_threads_" + std::to_string(threads) + ".lcmlog";
    MatchRun run;
    {
        match::MatchOptions o;
        o.sim.world.seed = 5;
        o.sim.threads = threads;
        o.sim.radio.loss_probability = 0.02;
        o.referee.rules.half_us = 20'000'000;
        o.log = path;
        o.log_full = true;
        match::Match m(o);
        m.run([&] { return m.simulation().now_s() >= seconds; });
        run.summary = m.summary_json();
        for (const char *key : {"\"wall_s\"", "\"real_time_factor\""}) {
            const auto at = run.summary.find(key);
            if (at != std::string::npos) {
                run.summary.erase(at, run.summary.find_first_of(",}", at) - at);
            }
        }
    }
    run.log = digest(path);
    lcm::LogFile log(path, "r");
    for (const lcm::LogEvent *e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
        if (e->channel == channel::ai_debug(Team::Blue) || e->channel == channel::ai_debug(Team::Yellow)) {
            skuba::ai_debug_t d;
            if (d.decode(e->data, 0, e->datalen) >= 0) {
                ++run.ai_frames;
                for (const auto &r : d.robots) {
                    run.kick_requests += r.kick != 0 ? 1 : 0;
                }
            }
        } else if (e->channel == channel::kGroundTruth) {
            skuba::ground_truth_t g;
            if (g.decode(e->data, 0, e->datalen) >= 0) {
                run.max_ball_speed_m_s = std::max(run.max_ball_speed_m_s, std::hypot(g.ball_vx, g.ball_vy));
            }
        }
    }
    std::remove(path.c_str());
    std::printf("match, threads %d: log of %zu bytes, FNV-1a %016llx; %llu AI frames, %llu kick requests, "
                "ball up to %.2f m/s\n",
                threads, run.log.bytes, static_cast<unsigned long long>(run.log.fnv1a),
                static_cast<unsigned long long>(run.ai_frames),
                static_cast<unsigned long long>(run.kick_requests), run.max_ball_speed_m_s);
    return run;
}

TEST(HilThreads, MatchLogsAndSummariesOf15SecondsWithTwoAIsAreByteIdenticalFor1And2And4Threads)
{
    constexpr double kSeconds = 15.0;
    const MatchRun one = run_match(1, kSeconds);
    // Both AIs ran most of their 60 Hz frames (they start with the first referee message)
    // and the kick-off was kicked: the ball moved faster than any robot drives.
    ASSERT_GE(one.ai_frames, static_cast<std::uint64_t>(2 * 60 * (kSeconds - 2.0)));
    ASSERT_GT(one.kick_requests, 0u);
    ASSERT_GT(one.max_ball_speed_m_s, 1.5);
    for (int n : {2, 4}) {
        const MatchRun r = run_match(n, kSeconds);
        EXPECT_EQ(r.log.bytes, one.log.bytes) << n << " threads";
        EXPECT_EQ(r.log.fnv1a, one.log.fnv1a) << n << " threads";
        EXPECT_EQ(r.summary, one.summary) << n << " threads";
    }
}

} // namespace
} // namespace skuba::sim
