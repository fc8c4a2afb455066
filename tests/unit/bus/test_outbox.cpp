// Outbox: messages held back for a bus and published later, in the order added. Two
// producers filling their outboxes at the same time on two threads, then published one
// after the other, give the bus and its log the same bytes in the same order as the two
// publishing directly one after the other.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "lcm_types/bus/bus.hpp"
#include "lcm_types/bus/outbox.hpp"
#include "skuba/radio_frame_t.hpp"

namespace skuba {
namespace {

skuba::radio_frame_t frame(int team, int32_t seq)
{
    skuba::radio_frame_t f;
    f.utime = seq;
    f.team = static_cast<int8_t>(team);
    f.robot_id = static_cast<int8_t>(seq % 6);
    f.direction = 0;
    f.sequence = seq;
    f.payload.assign(static_cast<std::size_t>(seq % 20), static_cast<uint8_t>(seq));
    f.length = static_cast<int16_t>(f.payload.size());
    return f;
}

// Producer `team`'s round `round`: commands on its command channel, then one on its debug
// channel (the order of an AI frame).
template <class Publish> void produce(int team, int round, Publish &&publish)
{
    const std::string cmd = team == 0 ? "SKUBA_RADIO_CMD_BLUE" : "SKUBA_RADIO_CMD_YELLOW";
    const std::string dbg = team == 0 ? "DEBUG_BLUE" : "DEBUG_YELLOW";
    for (int32_t i = 0; i < 200; ++i) {
        publish(cmd, frame(team, round * 1000 + i));
    }
    publish(dbg, frame(team, round * 1000 + 999));
}

std::vector<char> read_bytes(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string temp_log(const char *name) { return (std::filesystem::temp_directory_path() / name).string(); }

TEST(Outbox, HoldsMessagesUntilPublishedThenDeliversThemInTheOrderAdded)
{
    Bus bus("memq://");
    std::vector<int32_t> got;
    bus.subscribe<skuba::radio_frame_t>("SKUBA_RADIO_CMD_BLUE",
                                        [&](const auto &m) { got.push_back(m.sequence); });
    bus.subscribe<skuba::radio_frame_t>("DEBUG_BLUE", [&](const auto &m) { got.push_back(-m.sequence); });
    Outbox out;
    out.add("SKUBA_RADIO_CMD_BLUE", frame(0, 1));
    out.add("DEBUG_BLUE", frame(0, 2));
    out.add("SKUBA_RADIO_CMD_BLUE", frame(0, 3));
    EXPECT_EQ(out.size(), 3u);
    EXPECT_EQ(out.channel(1), "DEBUG_BLUE");
    EXPECT_EQ(bus.handle_ready(), 0); // nothing on the bus yet
    out.publish_to(bus);
    EXPECT_TRUE(out.empty());
    EXPECT_EQ(bus.handle_ready(), 3);
    EXPECT_EQ(got, (std::vector<int32_t>{1, -2, 3}));
    // Reused: the second filling publishes only its own messages.
    out.add("DEBUG_BLUE", frame(0, 4));
    out.publish_to(bus);
    EXPECT_EQ(bus.handle_ready(), 1);
    EXPECT_EQ(got.back(), -4);
}

TEST(Outbox, TwoProducersFilledOnTwoThreadsThenPublishedInTurnLogTheBytesOfDirectPublishing)
{
    const std::string direct_path = temp_log("skuba_test_outbox_direct.lcmlog");
    const std::string held_path = temp_log("skuba_test_outbox_held.lcmlog");
    {
        Bus bus("memq://");
        bus.open_log(direct_path);
        for (int round = 0; round < 3; ++round) {
            bus.set_time(16'667 * round);
            for (int team = 0; team < 2; ++team) {
                produce(team, round, [&](const std::string &c, const auto &m) { bus.publish(c, m); });
            }
        }
    }
    {
        Bus bus("memq://");
        bus.open_log(held_path);
        Outbox boxes[2];
        for (int round = 0; round < 3; ++round) {
            bus.set_time(16'667 * round);
            std::thread other(
                [&] { produce(1, round, [&](const std::string &c, const auto &m) { boxes[1].add(c, m); }); });
            produce(0, round, [&](const std::string &c, const auto &m) { boxes[0].add(c, m); });
            other.join();
            boxes[0].publish_to(bus);
            boxes[1].publish_to(bus);
        }
        EXPECT_EQ(bus.logged_events(), 3u * 2u * 201u);
    }
    const std::vector<char> direct = read_bytes(direct_path);
    const std::vector<char> held = read_bytes(held_path);
    std::remove(direct_path.c_str());
    std::remove(held_path.c_str());
    ASSERT_GT(direct.size(), 3u * 2u * 201u * 30u);
    EXPECT_EQ(held, direct);
}

} // namespace
} // namespace skuba
