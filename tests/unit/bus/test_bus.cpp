#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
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

} // namespace
} // namespace skuba
