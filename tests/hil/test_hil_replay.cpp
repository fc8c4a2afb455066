// A log rebuilds its run: a match's log holds the simulator's configuration and every
// input it consumed (the AIs' radio frames, the referee's ball placements), and a replay
// from the log alone gives the same vision, ground truth and robot feedback, bit for bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "common/channels.hpp"
#include "match/match.hpp"
#include "sim/fil/replay.hpp"
#include "sim/fil/run_loop.hpp"

namespace skuba::sim {
namespace {

struct Event {
    std::int64_t utime;
    std::string channel;
    std::vector<std::uint8_t> data;
    bool operator==(const Event &o) const
    {
        return utime == o.utime && channel == o.channel && data == o.data;
    }
};

// The simulator's outputs in a log, in order.
std::vector<Event> outputs(const std::string &path)
{
    const std::vector<std::string> channels = {channel::kVision, channel::kGroundTruth,
                                               channel::radio_feedback(Team::Blue),
                                               channel::radio_feedback(Team::Yellow)};
    std::vector<Event> out;
    lcm::LogFile log(path, "r");
    EXPECT_TRUE(log.good()) << path;
    for (const lcm::LogEvent *e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
        if (std::find(channels.begin(), channels.end(), e->channel) == channels.end()) {
            continue;
        }
        const auto *d = static_cast<const std::uint8_t *>(e->data);
        out.push_back(Event{e->timestamp, e->channel, std::vector<std::uint8_t>(d, d + e->datalen)});
    }
    return out;
}

TEST(HilReplay, AReplayOfAMatchLogGivesTheSameVisionGroundTruthAndFeedbackBitForBit)
{
    const std::string recorded = ::testing::TempDir() + "replay_recorded.lcmlog";
    const std::string replayed = ::testing::TempDir() + "replay_replayed.lcmlog";
    {
        match::MatchOptions o;
        o.sim.world.seed = 7;
        o.sim.radio.loss_probability = 0.05; // the radio's own randomness must repeat too
        o.sim.camera.drop_probability = 0.01;
        o.referee.rules.half_us = 4'000'000;
        o.referee.rules.half_time_us = 1'000'000;
        o.log = recorded;
        o.log_full = true; // every output, to compare them all
        match::Match m(o);
        m.run();
    }
    ReplayLog log = read_replay_log(recorded);
    EXPECT_GT(log.inputs.size(), 1000u); // twelve robots' commands at 60 Hz
    {
        Bus bus("memq://");
        bus.open_log(replayed);
        Simulation sim(Simulation::config_from(log.config), bus);
        sim.replay(std::move(log.inputs));
        RunLoop loop(sim, bus, RunOptions{us_to_s(log.end_us), true});
        loop.run([] { return false; });
        EXPECT_EQ(sim.replay_pending(), 0u);
    }
    const std::vector<Event> a = outputs(recorded);
    const std::vector<Event> b = outputs(replayed);
    ASSERT_GT(a.size(), 1000u);
    // The recorded run may have gone on for part of a time slice after its last input.
    ASSERT_GE(b.size(), a.size() * 99 / 100);
    const std::size_t n = std::min(a.size(), b.size());
    std::size_t first_difference = n;
    for (std::size_t i = 0; i < n; ++i) {
        if (!(a[i] == b[i])) {
            first_difference = i;
            break;
        }
    }
    EXPECT_EQ(first_difference, n) << "first difference at event " << first_difference << " ("
                                   << (first_difference < n ? a[first_difference].channel : "") << " at "
                                   << (first_difference < n ? a[first_difference].utime : 0) << " us / "
                                   << (first_difference < n ? b[first_difference].channel : "") << " at "
                                   << (first_difference < n ? b[first_difference].utime : 0) << " us)";
    std::remove(recorded.c_str());
    std::remove(replayed.c_str());
}

TEST(HilReplay, AFileOfRandomBytesIsRefusedWithAMessageNotACrash)
{
    const std::string path = ::testing::TempDir() + "replay_garbage.lcmlog";
    {
        std::FILE *f = std::fopen(path.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        std::uint32_t x = 12345u;
        for (int i = 0; i < 100000; ++i) {
            x = x * 1664525u + 1013904223u; // a fixed pseudo-random byte stream
            std::fputc(static_cast<int>(x >> 24), f);
        }
        std::fclose(f);
    }
    EXPECT_THROW(read_replay_log(path), std::runtime_error);
    EXPECT_THROW(read_replay_log(path + ".missing"), std::runtime_error);
    std::remove(path.c_str());
}

} // namespace
} // namespace skuba::sim
