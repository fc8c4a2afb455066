#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "lcm_types/bus/bus.hpp"
#include "skuba/radio_frame_t.hpp"

namespace skuba {
namespace {

skuba::radio_frame_t frame(int32_t seq)
{
    skuba::radio_frame_t f;
    f.utime = seq;
    f.team = 0;
    f.robot_id = 3;
    f.direction = 0;
    f.sequence = seq;
    f.payload = {1, 2, 3, static_cast<uint8_t>(seq)};
    f.length = static_cast<int16_t>(f.payload.size());
    return f;
}

TEST(Bus, MemqDeliversPublishedMessagesInOrderToTypedSubscribers)
{
    Bus bus("memq://");
    std::vector<int32_t> got;
    bus.subscribe<skuba::radio_frame_t>("SKUBA_RADIO_CMD_BLUE",
                                        [&](const auto &m) { got.push_back(m.sequence); });
    for (int32_t s = 0; s < 5; ++s) {
        bus.publish("SKUBA_RADIO_CMD_BLUE", frame(s));
    }
    bus.publish("SKUBA_RADIO_CMD_YELLOW", frame(99)); // another channel: not delivered
    EXPECT_EQ(bus.handle_ready(), 5);                 // memq keeps no message nobody subscribed to
    EXPECT_EQ(got, (std::vector<int32_t>{0, 1, 2, 3, 4}));
    EXPECT_EQ(bus.handle_ready(), 0);
}

TEST(Bus, ASubscriptionSeesAnEmptyPayloadAfterALongerOne)
{
    // Each subscription decodes into a kept message; a zero-length array, which the
    // generated decoder leaves alone, must still arrive empty.
    Bus bus("memq://");
    std::vector<std::vector<uint8_t>> got;
    bus.subscribe<skuba::radio_frame_t>("X", [&](const auto &m) { got.push_back(m.payload); });
    skuba::radio_frame_t empty = frame(1);
    empty.payload.clear();
    empty.length = 0;
    bus.publish("X", frame(0));
    bus.publish("X", empty);
    bus.publish("X", frame(2));
    EXPECT_EQ(bus.handle_ready(), 3);
    EXPECT_EQ(got, (std::vector<std::vector<uint8_t>>{{1, 2, 3, 0}, {}, {1, 2, 3, 2}}));
}

TEST(Bus, AHandlerThatDispatchesAgainGetsBothMessagesWhole)
{
    Bus bus("memq://");
    std::vector<int32_t> got;
    bool nested = false;
    bus.subscribe<skuba::radio_frame_t>("X", [&](const skuba::radio_frame_t &m) {
        if (!nested) {
            nested = true;
            bus.publish("X", frame(7));
            bus.handle_ready(); // delivers frame 7 while m is still in use
        }
        got.push_back(m.sequence);
        got.push_back(m.payload.back());
    });
    bus.publish("X", frame(3));
    bus.handle_ready();
    EXPECT_EQ(got, (std::vector<int32_t>{7, 7, 3, 3}));
}

TEST(Bus, CountsUndecodableMessages)
{
    Bus bus("memq://");
    int ok = 0;
    bus.subscribe<skuba::radio_frame_t>("X", [&](const auto &) { ++ok; });
    const uint8_t junk[3] = {1, 2, 3};
    bus.publish_raw("X", junk, sizeof junk);
    bus.handle_ready();
    EXPECT_EQ(ok, 0);
    EXPECT_EQ(bus.undecodable(), 1u);
}

TEST(Bus, AMessageAfterHostileBytesArrivesWholeThoughTheKeptMessageWasHalfDecoded)
{
    // The kept message of a subscription may be left half written by a decode that
    // fails; the next message must still arrive exactly as published.
    Bus bus("memq://");
    std::vector<skuba::radio_frame_t> got;
    bus.subscribe<skuba::radio_frame_t>("X", [&](const auto &m) { got.push_back(m); });
    std::vector<uint8_t> bytes(static_cast<size_t>(frame(5).getEncodedSize()));
    ASSERT_GT(frame(5).encode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
    std::mt19937 rng(11);
    std::vector<skuba::radio_frame_t> sent;
    for (int k = 0; k < 200; ++k) {
        // Hostile: the frame cut short after its fields (the payload half read), or it
        // with random bytes written over a random span.
        std::vector<uint8_t> bad = bytes;
        if (k % 2 == 0) {
            bad.resize(bad.size() - 2);
        } else {
            const size_t from = rng() % bad.size();
            for (size_t i = from; i < bad.size(); ++i) {
                bad[i] = static_cast<uint8_t>(rng());
            }
        }
        bus.publish_raw("X", bad.data(), bad.size());
        skuba::radio_frame_t good = frame(k);
        good.payload.resize(static_cast<size_t>(k % 5)); // 0 to 4 bytes, shorter than the cut one's
        good.length = static_cast<int16_t>(good.payload.size());
        bus.publish("X", good);
        sent.push_back(good);
    }
    bus.handle_ready();
    // Some overwritten frames still decode (their bytes happen to form a valid frame):
    // every frame published whole arrives whole, in order, after whatever decoded before it.
    std::vector<skuba::radio_frame_t> whole;
    for (const auto &m : got) {
        if (m.robot_id == 3 && m.sequence == m.utime && m.sequence < 200 &&
            m.payload.size() == static_cast<size_t>(m.sequence % 5) &&
            m.sequence == static_cast<int32_t>(whole.size())) {
            whole.push_back(m);
        }
    }
    ASSERT_EQ(whole.size(), sent.size());
    for (size_t i = 0; i < sent.size(); ++i) {
        EXPECT_EQ(whole[i].sequence, sent[i].sequence);
        EXPECT_EQ(whole[i].length, sent[i].length);
        EXPECT_EQ(whole[i].payload, sent[i].payload);
    }
    EXPECT_GE(bus.undecodable(), 100u); // at least every cut-short frame
    EXPECT_EQ(got.size() + bus.undecodable(), 400u);
}

TEST(Bus, LogHoldsEveryPublishedEventStampedWithSimulatedTime)
{
    const std::string path = (std::filesystem::temp_directory_path() / "skuba_test_bus.lcmlog").string();
    {
        Bus bus("memq://");
        bus.open_log(path);
        for (int32_t s = 0; s < 3; ++s) {
            bus.set_time(1'000'000 + 16'667 * s);
            bus.publish("SKUBA_RADIO_CMD_BLUE", frame(s));
        }
        EXPECT_EQ(bus.logged_events(), 3u);
    }
    lcm::LogFile log(path, "r");
    ASSERT_TRUE(log.good());
    for (int32_t s = 0; s < 3; ++s) {
        const lcm::LogEvent *ev = log.readNextEvent();
        ASSERT_NE(ev, nullptr);
        EXPECT_EQ(ev->timestamp, 1'000'000 + 16'667 * s);
        EXPECT_EQ(ev->channel, "SKUBA_RADIO_CMD_BLUE");
        skuba::radio_frame_t m;
        ASSERT_GT(m.decode(ev->data, 0, ev->datalen), 0);
        EXPECT_EQ(m.sequence, s);
    }
    EXPECT_EQ(log.readNextEvent(), nullptr);
    std::remove(path.c_str());
}

TEST(Bus, RejectsABadUrl) { EXPECT_THROW(Bus("nonsense://"), std::runtime_error); }

// The same script of subscriptions, publications and handling on the bus's own memq://
// queue and on LCM's memq provider: the same deliveries (which handler, which message)
// in the same order. The script covers a message published before anyone subscribed
// (dropped), a regular-expression channel, subscriptions made and messages published by
// a handler during a dispatch, and a channel that is not a valid expression.
template <class Subscribe, class Publish, class Handle>
std::vector<std::string> run_script(Subscribe subscribe, Publish publish, Handle handle)
{
    std::vector<std::string> got;
    auto note = [&got](const std::string &who) {
        return [&got, who](const void *data, std::size_t len) {
            got.push_back(who + ":" + std::string(static_cast<const char *>(data), len));
        };
    };
    publish("CH_A", "early"); // nobody subscribed yet: dropped
    subscribe("CH_A", note("a"));
    bool once = false;
    subscribe("CH_A", [&, note](const void *data, std::size_t len) {
        got.push_back("a2:" + std::string(static_cast<const char *>(data), len));
        if (!once) {
            once = true;
            subscribe("CH_A", note("late")); // not for this message, for the next ones
            subscribe("CH_.*", note("re-late"));
            publish("CH_B", "from-handler");
            publish("CH_A", "again");
        }
    });
    subscribe("CH_.*", note("re"));
    subscribe("CH_B", note("b"));
    subscribe("BAD(", note("bad"));
    publish("CH_A", "1");
    publish("CH_C", "2");
    publish("OTHER", "3");
    publish("BAD(", "4");
    got.push_back("handled " + std::to_string(handle()));
    publish("CH_B", "5");
    publish("CH_A", "6");
    got.push_back("handled " + std::to_string(handle()));
    got.push_back("handled " + std::to_string(handle()));
    return got;
}

TEST(Bus, MemqInProcessDeliversExactlyWhatLcmsMemqProviderDelivers)
{
    Bus bus("memq://");
    const std::vector<std::string> ours = run_script(
        [&](const std::string &ch, std::function<void(const void *, std::size_t)> fn) {
            bus.subscribe_raw(ch, std::move(fn));
        },
        [&](const std::string &ch, const std::string &bytes) {
            bus.publish_raw(ch, bytes.data(), bytes.size());
        },
        [&] { return bus.handle_ready(); });

    lcm::LCM lcm("memq://");
    ASSERT_TRUE(lcm.good());
    struct Fn {
        std::function<void(const void *, std::size_t)> fn;
        void on(const lcm::ReceiveBuffer *rbuf, const std::string &) { fn(rbuf->data, rbuf->data_size); }
    };
    std::vector<std::unique_ptr<Fn>> fns;
    const std::vector<std::string> theirs = run_script(
        [&](const std::string &ch, std::function<void(const void *, std::size_t)> fn) {
            fns.push_back(std::make_unique<Fn>(Fn{std::move(fn)}));
            lcm.subscribe(ch, &Fn::on, fns.back().get());
        },
        [&](const std::string &ch, const std::string &bytes) {
            lcm.publish(ch, bytes.data(), static_cast<unsigned>(bytes.size()));
        },
        [&] {
            int n = 0;
            while (lcm.handleTimeout(0) > 0) {
                ++n;
            }
            return n;
        });

    EXPECT_EQ(ours, theirs);
    EXPECT_GE(ours.size(), 15u); // the script delivered something worth comparing
}

} // namespace
} // namespace skuba
