// Radio channel model: loss, duplication, reordering rates and latency.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sim/radio_channel.hpp"

namespace skuba::sim {
namespace {

constexpr int kFrames = 20000;

struct Outcome {
    std::size_t delivered = 0;
    std::size_t unique = 0;
    std::size_t inversions = 0; // a frame arriving after a later-sent one
    std::vector<RadioDelivery> all;
};

Outcome run(const RadioChannelConfig &cfg, std::uint64_t seed)
{
    RadioChannel ch(cfg, seed, 1);
    Outcome o;
    std::set<std::uint64_t> seen;
    std::uint64_t max_seq = 0;
    bool any = false;
    auto take = [&](std::vector<RadioDelivery> v) {
        for (auto &d : v) {
            ++o.delivered;
            if (seen.insert(d.sequence).second) {
                ++o.unique;
                if (any && d.sequence < max_seq) {
                    ++o.inversions;
                }
            }
            if (!any || d.sequence > max_seq) {
                max_seq = d.sequence;
            }
            any = true;
            o.all.push_back(std::move(d));
        }
    };
    std::int64_t t = 0;
    for (int k = 0; k < kFrames; ++k) {
        ch.send(t, {static_cast<std::uint8_t>(k), static_cast<std::uint8_t>(k >> 8)});
        t += 16667; // 60 Hz commands
        take(ch.receive(t));
    }
    take(ch.receive(t + 1000000));
    return o;
}

double four_se(double p) { return 4.0 * std::sqrt(p * (1.0 - p) / kFrames); }

TEST(SimRadio, LossRateMatchesProbabilityWithinFourStandardErrors)
{
    RadioChannelConfig cfg;
    cfg.loss_probability = 0.1;
    const Outcome o = run(cfg, 1);
    EXPECT_NEAR(1.0 - static_cast<double>(o.unique) / kFrames, 0.1, four_se(0.1));
    EXPECT_EQ(o.delivered, o.unique);
    EXPECT_EQ(o.inversions, 0u);
}

TEST(SimRadio, DuplicationRateMatchesProbabilityWithinFourStandardErrors)
{
    RadioChannelConfig cfg;
    cfg.duplicate_probability = 0.05;
    const Outcome o = run(cfg, 2);
    EXPECT_EQ(o.unique, static_cast<std::size_t>(kFrames));
    EXPECT_NEAR(static_cast<double>(o.delivered - o.unique) / kFrames, 0.05, four_se(0.05));
}

TEST(SimRadio, ReorderRateMatchesProbabilityWithinFourStandardErrors)
{
    RadioChannelConfig cfg;
    cfg.reorder_probability = 0.08;
    const Outcome o = run(cfg, 3);
    EXPECT_EQ(o.unique, static_cast<std::size_t>(kFrames));
    // A reordered frame arrives right after its successor. Two in a row count once.
    const double expected = 0.08 * (1.0 - 0.08);
    EXPECT_NEAR(static_cast<double>(o.inversions) / kFrames, expected, four_se(expected));
}

TEST(SimRadio, EveryFrameArrivesExactlyTheLatencyAfterItWasSent)
{
    RadioChannelConfig cfg;
    cfg.latency_s = 0.0042;
    RadioChannel ch(cfg, 9, 0);
    for (std::int64_t t = 0; t < 100000; t += 1000) {
        ch.send(t, {1, 2, 3});
        for (const RadioDelivery &d : ch.receive(t)) {
            EXPECT_EQ(d.time_us, static_cast<std::int64_t>(d.sequence) * 1000 + 4200);
            EXPECT_EQ(d.payload, (std::vector<std::uint8_t>{1, 2, 3}));
        }
    }
    EXPECT_TRUE(ch.receive(3999).empty());
    EXPECT_EQ(ch.stats().sent, 100u);
}

TEST(SimRadio, JitterDelaysFramesUniformlyWithinTheConfiguredBound)
{
    RadioChannelConfig cfg;
    cfg.latency_s = 0.002;
    cfg.jitter_s = 0.003;
    RadioChannel ch(cfg, 4, 0);
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < 5000; ++k) {
        ch.send(k * 10000LL, {});
        for (const RadioDelivery &d : ch.receive(k * 10000LL + 9999)) {
            const double delay =
                static_cast<double>(d.time_us - static_cast<std::int64_t>(d.sequence) * 10000);
            EXPECT_GE(delay, 2000.0);
            EXPECT_LE(delay, 5000.0);
            sum += delay;
            ++n;
        }
    }
    EXPECT_EQ(n, 5000);
    EXPECT_NEAR(sum / n, 3500.0, 40.0);
}

TEST(SimRadio, HeldFrameIsReleasedWhenNoNextFrameComes)
{
    RadioChannelConfig cfg;
    cfg.reorder_probability = 1.0;
    RadioChannel ch(cfg, 5, 0);
    ch.send(0, {42});
    EXPECT_TRUE(ch.receive(10000).empty());
    const auto late = ch.receive(60000);
    ASSERT_EQ(late.size(), 1u);
    EXPECT_EQ(late[0].payload[0], 42);
}

TEST(SimRadio, LinkDirectionsUseIndependentStreams)
{
    RadioChannelConfig cfg;
    cfg.loss_probability = 0.5;
    RadioLink link(cfg, 77, 0, 3);
    int same = 0;
    for (int k = 0; k < 200; ++k) {
        link.to_robot.send(k * 1000, {});
        link.to_host.send(k * 1000, {});
    }
    const auto a = link.to_robot.receive(1000000);
    const auto b = link.to_host.receive(1000000);
    std::set<std::uint64_t> sa;
    for (const auto &d : a) {
        sa.insert(d.sequence);
    }
    for (const auto &d : b) {
        same += sa.count(d.sequence) ? 1 : 0;
    }
    EXPECT_NE(a.size(), 0u);
    EXPECT_LT(same, static_cast<int>(std::min(a.size(), b.size()))); // not the same frames lost
}

TEST(SimRadio, ReceiveIntoAKeptVectorDeliversWhatReceiveReturns)
{
    RadioChannelConfig cfg;
    cfg.jitter_s = 0.01;
    cfg.loss_probability = 0.1;
    cfg.duplicate_probability = 0.1;
    cfg.reorder_probability = 0.1;
    RadioChannel a(cfg, 9, 2);
    RadioChannel b(cfg, 9, 2);
    std::vector<RadioDelivery> kept;
    std::size_t delivered = 0;
    for (int k = 0; k < 2000; ++k) {
        const std::int64_t t = k * 1667LL;
        const std::uint8_t bytes[3] = {static_cast<std::uint8_t>(k), static_cast<std::uint8_t>(k >> 8), 7};
        const std::size_t n = 1u + static_cast<std::size_t>(k % 3); // frames of 1 to 3 bytes
        a.send(t, std::vector<std::uint8_t>(bytes, bytes + n));
        b.send(t, bytes, n); // into a buffer the channel kept
        const std::vector<RadioDelivery> got = a.receive(t);
        b.receive(t, kept);
        ASSERT_EQ(got.size(), kept.size()) << "at " << t << " us";
        for (std::size_t i = 0; i < got.size(); ++i) {
            EXPECT_EQ(got[i].time_us, kept[i].time_us);
            EXPECT_EQ(got[i].sequence, kept[i].sequence);
            EXPECT_EQ(got[i].payload, kept[i].payload);
        }
        delivered += got.size();
        EXPECT_EQ(a.in_flight(), b.in_flight());
    }
    EXPECT_GT(delivered, 1500u);
}

} // namespace
} // namespace skuba::sim
