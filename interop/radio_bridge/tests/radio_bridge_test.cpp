// The serial framing (COBS, CRC-16) and the bridge against a pseudo-terminal standing in
// for the base station: frames both ways, garbage, truncated frames, bad CRC, and the
// device vanishing and coming back.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <random>

#include "common/channels.hpp"
#include "firmware/common/crc16.h"
#include "interop/gc/tests/fake_peer.hpp"
#include "interop/radio_bridge/bridge.hpp"

namespace skuba::radio_bridge {
namespace {

using gc::test::from_hex;
using gc::test::to_hex;

std::string cobs(const std::string &hex)
{
    const auto b = from_hex(hex);
    return to_hex(cobs_encode(reinterpret_cast<const std::uint8_t *>(b.data()), b.size()));
}

TEST(Cobs, KnownVectors)
{
    EXPECT_EQ(cobs("00"), "0101");
    EXPECT_EQ(cobs("0000"), "010101");
    EXPECT_EQ(cobs("11220033"), "03112202"
                                "33");
    EXPECT_EQ(cobs("11223344"), "0511223344");
    EXPECT_EQ(cobs(""), "01");
}

TEST(Cobs, RoundTripOfEveryLengthUpTo600BytesHasNoZeroByte)
{
    std::mt19937 rng(3);
    for (std::size_t n = 0; n <= 600; ++n) {
        std::string data(n, '\0');
        for (auto &c : data) {
            c = static_cast<char>(rng() % 4 == 0 ? 0 : rng());
        }
        const auto enc = cobs_encode(reinterpret_cast<const std::uint8_t *>(data.data()), data.size());
        EXPECT_EQ(enc.find('\0'), std::string::npos);
        const auto dec = cobs_decode(reinterpret_cast<const std::uint8_t *>(enc.data()), enc.size());
        ASSERT_TRUE(dec);
        EXPECT_EQ(*dec, data) << n;
    }
}

LinkFrame command(int robot, std::vector<std::uint8_t> payload)
{
    LinkFrame f;
    f.type = FrameType::ToRobot;
    f.team = 1;
    f.robot_id = robot;
    f.sequence = 0x2A;
    f.payload = std::move(payload);
    return f;
}

TEST(LinkFrame, ByteMapIsTypeAddressSequenceLengthPayloadCrcBigEndian)
{
    const auto bytes = encode_frame(command(5, {0x00, 0x10}));
    ASSERT_TRUE(bytes);
    const auto packet = cobs_decode(reinterpret_cast<const std::uint8_t *>(bytes->data()), bytes->size() - 1);
    ASSERT_TRUE(packet);
    // type 01, address 1000 0101 (yellow, robot 5), sequence 2a, length 02, payload 00 10, CRC
    EXPECT_EQ(to_hex(packet->substr(0, 6)), "01852a020010");
    const std::uint16_t crc = crc16_ccitt(reinterpret_cast<const std::uint8_t *>(packet->data()), 6);
    EXPECT_EQ(static_cast<std::uint8_t>((*packet)[6]), crc >> 8);
    EXPECT_EQ(static_cast<std::uint8_t>((*packet)[7]), crc & 0xFF);
    EXPECT_EQ(bytes->back(), '\0');
    EXPECT_FALSE(encode_frame(command(16, {})));
    EXPECT_FALSE(encode_frame(command(1, std::vector<std::uint8_t>(kMaxPayload + 1, 1))));
    EXPECT_TRUE(encode_frame(command(-1, std::vector<std::uint8_t>(kMaxPayload, 0))));
}

TEST(LinkFrame, DecoderCountsGarbageTruncationBadCrcAndResynchronises)
{
    Decoder d;
    std::vector<LinkFrame> got;
    auto feed = [&](const std::string &s) {
        d.feed(reinterpret_cast<const std::uint8_t *>(s.data()), s.size(),
               [&](const LinkFrame &f) { got.push_back(f); });
    };
    const std::string good = *encode_frame(command(3, {1, 2, 3}));
    std::string bad_crc = good;
    bad_crc[7] ^= 0x01; // the last payload byte
    const std::string truncated = good.substr(0, good.size() - 3) + std::string(1, '\0');
    feed(std::string("\x13\x37garbage", 9) + std::string(1, '\0'));
    feed(bad_crc);
    feed(truncated);
    feed(std::string(200, '\x55')); // no delimiter: oversize
    feed(good);                     // its delimiter ends the oversize run...
    feed(good);                     // ...and the next frame is whole again
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].robot_id, 3);
    EXPECT_EQ(got[0].team, 1);
    EXPECT_EQ(got[0].payload, (std::vector<std::uint8_t>{1, 2, 3}));
    EXPECT_EQ(d.stats().bad_crc, 1u);
    EXPECT_EQ(d.stats().oversize, 1u);
    EXPECT_GE(d.stats().bad_length + d.stats().bad_cobs + d.stats().bad_crc, 3u);
    EXPECT_GT(d.stats().garbage_bytes, 200u);
}

TEST(LinkFrame, RandomBytesNeverCrash)
{
    std::mt19937 rng(7);
    Decoder d;
    std::string junk(100000, '\0');
    for (auto &c : junk) {
        c = static_cast<char>(rng() % 16 == 0 ? 0 : rng());
    }
    std::size_t frames = 0;
    d.feed(reinterpret_cast<const std::uint8_t *>(junk.data()), junk.size(),
           [&](const LinkFrame &) { ++frames; });
    EXPECT_EQ(frames, d.stats().frames);
}

// A pseudo-terminal pair: the master is the base station, the bridge opens a stable
// symlink to the slave (as a udev name would be), which a test can remove and re-create.
class BaseStation {
public:
    explicit BaseStation(const std::string &link) : link_(link) { plug(); }
    ~BaseStation() { unplug(); }
    void plug()
    {
        master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
        ::grantpt(master_);
        ::unlockpt(master_);
        ::fcntl(master_, F_SETFL, O_NONBLOCK);
        ::unlink(link_.c_str());
        EXPECT_EQ(::symlink(::ptsname(master_), link_.c_str()), 0);
    }
    void unplug()
    {
        if (master_ >= 0) {
            ::close(master_);
            master_ = -1;
        }
        ::unlink(link_.c_str());
    }
    void write(const std::string &bytes)
    {
        EXPECT_EQ(::write(master_, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
    }
    std::string read_available(int timeout_ms)
    {
        std::string out;
        pollfd p{master_, POLLIN, 0};
        while (::poll(&p, 1, timeout_ms) > 0) {
            char buf[512];
            const ssize_t n = ::read(master_, buf, sizeof buf);
            if (n <= 0) {
                break;
            }
            out.append(buf, static_cast<std::size_t>(n));
            timeout_ms = 20;
        }
        return out;
    }

private:
    std::string link_;
    int master_ = -1;
};

skuba::radio_frame_t radio_command(int robot, std::vector<std::uint8_t> bytes)
{
    skuba::radio_frame_t f;
    f.utime = 0;
    f.team = 1;
    f.robot_id = static_cast<std::int8_t>(robot);
    f.direction = skuba::radio_frame_t::DIR_HOST_TO_ROBOT;
    f.sequence = 0x12A;
    f.length = static_cast<std::int16_t>(bytes.size());
    f.payload = std::move(bytes);
    return f;
}

TEST(RadioBridge, FramesCrossBetweenLcmAndAPseudoTerminalBothWays)
{
    const std::string link = ::testing::TempDir() + "skuba-base-station";
    BaseStation base(link);
    Bus bus("memq://");
    BridgeOptions opt;
    opt.device = link;
    opt.team = Team::Yellow;
    Bridge bridge(bus, opt);
    ASSERT_TRUE(bridge.device_open()) << bridge.last_error();
    std::vector<skuba::radio_frame_t> feedback;
    bus.subscribe<skuba::radio_frame_t>(channel::radio_feedback(Team::Yellow),
                                        [&](const skuba::radio_frame_t &f) { feedback.push_back(f); });

    bus.publish(channel::radio_command(Team::Yellow), radio_command(4, {0xA5, 0x00, 0x5A}));
    bus.handle_ready();
    LinkFrame expect = command(4, {0xA5, 0x00, 0x5A});
    expect.sequence = 0x2A;
    EXPECT_EQ(to_hex(base.read_available(500)), to_hex(*encode_frame(expect)));

    LinkFrame reply = command(4, {0x01, 0x02});
    reply.type = FrameType::FromRobot;
    base.write("\x01\x02junk" + std::string(1, '\0') + *encode_frame(reply));
    for (int i = 0; i < 50 && bridge.stats().from_robots == 0; ++i) {
        bridge.poll(20);
    }
    bus.handle_ready();
    ASSERT_EQ(feedback.size(), 1u);
    EXPECT_EQ(feedback[0].robot_id, 4);
    EXPECT_EQ(feedback[0].direction, int{skuba::radio_frame_t::DIR_ROBOT_TO_HOST});
    EXPECT_EQ(feedback[0].payload, (std::vector<std::uint8_t>{0x01, 0x02}));
    EXPECT_GT(bridge.decode_stats().garbage_bytes, 0u);
}

TEST(RadioBridge, DeviceThatVanishesIsReopenedWhenItReappears)
{
    const std::string link = ::testing::TempDir() + "skuba-base-station-2";
    BaseStation base(link);
    Bus bus("memq://");
    BridgeOptions opt;
    opt.device = link;
    opt.team = Team::Yellow;
    opt.backoff_min_ms = 1;
    opt.backoff_max_ms = 5;
    Bridge bridge(bus, opt);
    ASSERT_TRUE(bridge.device_open());

    base.unplug();
    for (int i = 0; i < 50 && bridge.device_open(); ++i) {
        bridge.poll(10);
    }
    EXPECT_FALSE(bridge.device_open());
    EXPECT_EQ(bridge.stats().disconnects, 1u);
    bridge.send(radio_command(1, {0x01}));
    EXPECT_EQ(bridge.stats().dropped_offline, 1u);

    base.plug();
    for (int i = 0; i < 200 && !bridge.device_open(); ++i) {
        bridge.poll(5);
    }
    ASSERT_TRUE(bridge.device_open())
        << bridge.last_error() << " opens " << bridge.stats().opens << " lost " << bridge.stats().disconnects
        << " failures " << bridge.stats().open_failures;
    EXPECT_EQ(bridge.stats().opens, 2u);
    bridge.send(radio_command(1, {0x01}));
    EXPECT_EQ(bridge.stats().to_robots, 1u);
    EXPECT_FALSE(base.read_available(500).empty());
}

TEST(RadioBridge, CommandsThatCannotBeFramedAreCountedNotSent)
{
    const std::string link = ::testing::TempDir() + "skuba-base-station-3";
    BaseStation base(link);
    Bus bus("memq://");
    BridgeOptions opt;
    opt.device = link;
    opt.team = Team::Yellow;
    Bridge bridge(bus, opt);
    auto wrong_length = radio_command(1, {1, 2, 3});
    wrong_length.length = 10;
    bridge.send(wrong_length);
    auto other_team = radio_command(1, {1});
    other_team.team = 0;
    bridge.send(other_team);
    bridge.send(radio_command(1, std::vector<std::uint8_t>(kMaxPayload + 1, 7)));
    EXPECT_EQ(bridge.stats().dropped_invalid, 3u);
    EXPECT_EQ(bridge.stats().to_robots, 0u);
}

} // namespace
} // namespace skuba::radio_bridge
