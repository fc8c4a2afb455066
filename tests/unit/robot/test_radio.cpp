// Radio protocol: the codec round-trips, the byte-fed parser rejects every kind of bad
// frame (and counts each reason), resynchronises after garbage at every offset, ignores
// frames for other robots, and the robot-side receiver stops after its timeout.
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <vector>

extern "C" {
#include "robot/radio.h"
}

namespace {

constexpr uint8_t kTeam = RADIO_TEAM_YELLOW;
constexpr uint8_t kId = 7;

radio_command_t body_command(int16_t vx, int16_t vy, int16_t w, uint8_t seq = 1)
{
    radio_command_t c{};
    c.team = kTeam;
    c.robot_id = kId;
    c.sequence = seq;
    c.mode = RADIO_MODE_BODY;
    c.vx_mm_s = vx;
    c.vy_mm_s = vy;
    c.omega_mrad_s = w;
    c.dribbler_rpm = 8000;
    c.kick_device = RADIO_KICK_CHIP;
    c.kick_trigger = RADIO_TRIGGER_BREAKBEAM;
    c.kick_power = 200;
    c.charge_enable = true;
    return c;
}

std::vector<uint8_t> encode(const radio_command_t &c)
{
    std::vector<uint8_t> f(RADIO_COMMAND_BYTES);
    EXPECT_EQ(radio_encode_command(&c, f.data()), RADIO_OK);
    return f;
}

// Re-seals a command frame after its bytes were edited (valid CRC, edited content).
void reseal(std::vector<uint8_t> &f, uint8_t type = RADIO_TYPE_COMMAND)
{
    frame_seal(&radio_command_format, type, f.data(), static_cast<uint8_t>(f.size()));
}

struct Robot {
    radio_parser_t p;
    Robot(uint8_t team = kTeam, uint8_t id = kId)
    {
        EXPECT_TRUE(radio_parser_init(&p, RADIO_ROLE_ROBOT, team, id));
    }
    int feed(const std::vector<uint8_t> &bytes, radio_command_t *last = nullptr)
    {
        int n = 0;
        for (uint8_t b : bytes) {
            radio_command_t c;
            if (radio_parser_feed_command(&p, b, &c)) {
                ++n;
                if (last) {
                    *last = c;
                }
            }
        }
        return n;
    }
    radio_counters_t counters() const
    {
        radio_counters_t c;
        radio_parser_counters(&p, &c);
        return c;
    }
};

// Deterministic garbage without the sync pair in it.
std::vector<uint8_t> garbage(size_t n, uint32_t seed)
{
    std::vector<uint8_t> g;
    uint32_t x = seed * 2654435761u + 1u;
    while (g.size() < n) {
        x = x * 1664525u + 1013904223u;
        const auto b = static_cast<uint8_t>(x >> 24);
        if (!g.empty() && g.back() == RADIO_SYNC0 && b == RADIO_SYNC1) {
            continue;
        }
        g.push_back(b);
    }
    return g;
}

TEST(RadioCodec, BothFramesFitOne32BytePayload)
{
    EXPECT_LE(RADIO_COMMAND_BYTES, RADIO_PAYLOAD_BYTES);
    EXPECT_LE(RADIO_FEEDBACK_BYTES, RADIO_PAYLOAD_BYTES);
}

TEST(RadioCodec, BodyCommandOf1500MmPerSecondRoundTripsToTheSameBytes)
{
    const radio_command_t c = body_command(1500, -700, 3141);
    const auto f = encode(c);
    EXPECT_EQ(f[0], RADIO_SYNC0);
    EXPECT_EQ(f[1], RADIO_SYNC1);
    EXPECT_EQ(f[2], RADIO_COMMAND_BYTES);
    EXPECT_EQ(f[5], 0x17u);              // yellow team bit + id 7
    EXPECT_EQ(f[8] | (f[9] << 8), 1500); // vx little-endian
    radio_command_t d;
    ASSERT_EQ(radio_decode_command(f.data(), f.size(), &d), RADIO_OK);
    EXPECT_EQ(d.vx_mm_s, 1500);
    EXPECT_EQ(d.vy_mm_s, -700);
    EXPECT_EQ(d.omega_mrad_s, 3141);
    EXPECT_EQ(d.kick_device, RADIO_KICK_CHIP);
    EXPECT_EQ(d.kick_trigger, RADIO_TRIGGER_BREAKBEAM);
    EXPECT_EQ(d.kick_power, 200);
    EXPECT_TRUE(d.charge_enable);
    EXPECT_EQ(encode(d), f);
}

TEST(RadioCodec, WheelAndDutyAndStopModesRoundTripToTheSameBytes)
{
    radio_command_t w{};
    w.team = kTeam;
    w.robot_id = kId;
    w.mode = RADIO_MODE_WHEEL;
    const int16_t crad[4] = {30000, -30000, 12345, -1};
    std::memcpy(w.wheel_crad_s, crad, sizeof crad);
    radio_command_t d;
    auto f = encode(w);
    ASSERT_EQ(radio_decode_command(f.data(), f.size(), &d), RADIO_OK);
    EXPECT_EQ(0, std::memcmp(d.wheel_crad_s, crad, sizeof crad));
    EXPECT_EQ(encode(d), f);

    radio_command_t u{};
    u.team = kTeam;
    u.robot_id = kId;
    u.mode = RADIO_MODE_DUTY;
    const int16_t duty[4] = {32767, -32767, 0, 16384};
    std::memcpy(u.duty_q15, duty, sizeof duty);
    f = encode(u);
    ASSERT_EQ(radio_decode_command(f.data(), f.size(), &d), RADIO_OK);
    EXPECT_EQ(0, std::memcmp(d.duty_q15, duty, sizeof duty));
    EXPECT_EQ(encode(d), f);

    radio_command_t s;
    radio_command_stop(&s, kTeam, kId);
    f = encode(s);
    ASSERT_EQ(radio_decode_command(f.data(), f.size(), &d), RADIO_OK);
    EXPECT_EQ(d.mode, RADIO_MODE_STOP);
    EXPECT_EQ(encode(d), f);
}

TEST(RadioCodec, FeedbackWithBatteryAt15VoltsRoundTripsToTheSameBytes)
{
    radio_feedback_t fb{};
    fb.team = kTeam;
    fb.robot_id = kId;
    fb.ack_sequence = 200;
    fb.wheel_crad_s[0] = 1234;
    fb.wheel_crad_s[3] = -30000;
    fb.vx_mm_s = -4999;
    fb.vy_mm_s = 5000;
    fb.omega_mrad_s = -30000;
    fb.battery_mv = 15000;
    fb.capacitor_v = 250;
    fb.status = RADIO_STATUS_BALL | RADIO_STATUS_KICKER_READY;
    fb.fault_flags = RADIO_FAULT_KICKER_LINK | RADIO_FAULT_BATTERY_LOW;
    uint8_t f[RADIO_FEEDBACK_BYTES];
    ASSERT_EQ(radio_encode_feedback(&fb, f), RADIO_OK);
    radio_feedback_t d;
    ASSERT_EQ(radio_decode_feedback(f, sizeof f, &d), RADIO_OK);
    EXPECT_EQ(d.battery_mv, 15000);
    EXPECT_EQ(d.capacitor_v, 250);
    EXPECT_EQ(d.fault_flags, RADIO_FAULT_KICKER_LINK | RADIO_FAULT_BATTERY_LOW);
    uint8_t g[RADIO_FEEDBACK_BYTES];
    ASSERT_EQ(radio_encode_feedback(&d, g), RADIO_OK);
    EXPECT_EQ(0, std::memcmp(f, g, sizeof f));
}

TEST(RadioCodec, EncoderRefusesSpeedsBeyond5MetresPerSecondAndInconsistentFields)
{
    radio_command_t c = body_command(5001, 0, 0);
    uint8_t f[RADIO_COMMAND_BYTES];
    EXPECT_EQ(radio_encode_command(&c, f), RADIO_BAD_FIELD);
    c = body_command(0, 0, 30001);
    EXPECT_EQ(radio_encode_command(&c, f), RADIO_BAD_FIELD);
    c = body_command(0, 0, 0);
    c.dribbler_rpm = 15001;
    EXPECT_EQ(radio_encode_command(&c, f), RADIO_BAD_FIELD);
    c = body_command(0, 0, 0);
    c.duty_q15[2] = 5; // a field of another mode
    EXPECT_EQ(radio_encode_command(&c, f), RADIO_BAD_FIELD);
    c = body_command(0, 0, 0);
    c.kick_device = RADIO_KICK_NONE; // power and trigger without a kick
    EXPECT_EQ(radio_encode_command(&c, f), RADIO_BAD_FIELD);
    c = body_command(0, 0, 0);
    c.robot_id = 16;
    EXPECT_EQ(radio_encode_command(&c, f), RADIO_BAD_FIELD);
    radio_feedback_t fb{};
    fb.capacitor_v = 251;
    uint8_t g[RADIO_FEEDBACK_BYTES];
    EXPECT_EQ(radio_encode_feedback(&fb, g), RADIO_BAD_FIELD);
}

TEST(RadioParser, AcceptsACommandFedByteByByte)
{
    Robot r;
    radio_command_t got{};
    EXPECT_EQ(r.feed(encode(body_command(100, 200, 300)), &got), 1);
    EXPECT_EQ(got.vx_mm_s, 100);
    EXPECT_EQ(r.counters().accepted, 1u);
    EXPECT_EQ(r.counters().frame.skipped_bytes, 0u);
}

TEST(RadioParser, RejectsABadLengthAndCountsIt)
{
    Robot r;
    auto f = encode(body_command(100, 0, 0));
    f[2] = RADIO_FEEDBACK_BYTES;
    EXPECT_EQ(r.feed(f), 0);
    EXPECT_EQ(r.counters().frame.bad_length, 1u);
    EXPECT_EQ(r.feed(encode(body_command(100, 0, 0))), 1);
}

TEST(RadioParser, RejectsAnotherProtocolVersionAndCountsIt)
{
    Robot r;
    auto f = encode(body_command(100, 0, 0));
    f[3] = RADIO_VERSION + 1;
    reseal(f); // frame_seal writes the current version: patch again after the CRC
    f[3] = RADIO_VERSION + 1;
    EXPECT_EQ(r.feed(f), 0);
    EXPECT_EQ(r.counters().frame.bad_version, 1u);
    EXPECT_EQ(r.feed(encode(body_command(100, 0, 0))), 1);
}

TEST(RadioParser, RejectsAFeedbackTypeOnTheCommandChannelAndCountsIt)
{
    Robot r;
    auto f = encode(body_command(100, 0, 0));
    reseal(f, RADIO_TYPE_FEEDBACK);
    EXPECT_EQ(r.feed(f), 0);
    EXPECT_EQ(r.counters().frame.bad_type, 1u);
}

TEST(RadioParser, RejectsEverySingleBitErrorAsBadCrcOrBadHeader)
{
    const auto good = encode(body_command(1234, -321, 77, 9));
    for (size_t bit = 0; bit < 8 * good.size(); ++bit) {
        Robot r;
        auto f = good;
        f[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
        EXPECT_EQ(r.feed(f), 0) << "bit " << bit;
        const auto c = r.counters();
        EXPECT_EQ(c.accepted, 0u);
        const uint32_t rejections = c.frame.bad_crc + c.frame.bad_length + c.frame.bad_version +
                                    c.frame.bad_type + c.frame.skipped_bytes;
        EXPECT_GE(rejections, 1u) << "bit " << bit;
        EXPECT_EQ(r.feed(good), 1) << "recovers after bit " << bit;
    }
}

TEST(RadioParser, RejectsACorruptedPayloadAsBadCrc)
{
    Robot r;
    auto f = encode(body_command(1000, 0, 0));
    f[9] ^= 0x01;
    EXPECT_EQ(r.feed(f), 0);
    EXPECT_EQ(r.counters().frame.bad_crc, 1u);
}

TEST(RadioParser, IgnoresAFrameForAnotherRobotOrTeamAndCountsIt)
{
    Robot r;
    radio_command_t other = body_command(1000, 0, 0);
    other.robot_id = kId + 1;
    radio_command_t untouched = body_command(1, 2, 3);
    radio_command_t got = untouched;
    EXPECT_EQ(r.feed(encode(other), &got), 0);
    other = body_command(1000, 0, 0);
    other.team = RADIO_TEAM_BLUE;
    EXPECT_EQ(r.feed(encode(other), &got), 0);
    EXPECT_EQ(r.counters().other_robot, 2u);
    EXPECT_EQ(0, std::memcmp(&got, &untouched, sizeof got));
}

TEST(RadioParser, RejectsOutOfRangeFieldsWithAValidCrcAndCountsEach)
{
    struct Edit {
        size_t offset;
        uint8_t value;
    };
    // vx = 0x1771 = 6001 mm/s; omega = 0x7531 = 30001 mrad/s; value[3] != 0 in body mode;
    // dribbler 0x3A99 = 15001 rpm; kick device 3; reserved kick bit 7; reserved mode bit 3;
    // reserved address bit; duty -32768 in duty mode.
    const std::vector<std::vector<Edit>> edits = {
        {{8, 0x71}, {9, 0x17}},
        {{12, 0x31}, {13, 0x75}},
        {{14, 0x01}},
        {{16, 0x99}, {17, 0x3A}},
        {{18, 0x13}},
        {{18, 0x90}},
        {{7, 0x09}},
        {{5, 0x37}},
        {{7, 0x03}, {8, 0x00}, {9, 0x80}},
    };
    Robot r;
    uint32_t expected = 0;
    for (const auto &e : edits) {
        auto f = encode(body_command(100, 0, 0));
        for (const auto &x : e) {
            f[x.offset] = x.value;
        }
        reseal(f);
        EXPECT_EQ(r.feed(f), 0);
        EXPECT_EQ(r.counters().bad_field, ++expected);
    }
    EXPECT_EQ(r.counters().accepted, 0u);
    EXPECT_EQ(r.counters().frame.bad_crc, 0u);
}

TEST(RadioParser, ResynchronisesAfterGarbageOfEveryLengthUpTo64Bytes)
{
    const auto good = encode(body_command(-2500, 2500, -100, 42));
    for (size_t n = 0; n <= 64; ++n) {
        Robot r;
        auto bytes = garbage(n, static_cast<uint32_t>(n));
        bytes.insert(bytes.end(), good.begin(), good.end());
        radio_command_t got{};
        EXPECT_EQ(r.feed(bytes, &got), 1) << n << " garbage bytes";
        EXPECT_EQ(got.sequence, 42);
    }
}

TEST(RadioParser, FindsAFrameThatStartsInsideABrokenFrameCutAtEveryOffset)
{
    const auto a = encode(body_command(111, 0, 0, 1));
    const auto b = encode(body_command(222, 0, 0, 2));
    for (size_t cut = 1; cut < a.size(); ++cut) {
        Robot r;
        std::vector<uint8_t> bytes(a.begin(), a.begin() + static_cast<long>(cut));
        bytes.insert(bytes.end(), b.begin(), b.end());
        bytes.insert(bytes.end(), a.begin(), a.end());
        radio_command_t got{};
        EXPECT_EQ(r.feed(bytes, &got), 2) << "cut at " << cut;
        EXPECT_EQ(got.sequence, 1);
    }
}

TEST(RadioParser, HostRoleAcceptsFeedbackFromEveryRobotOfItsTeamOnly)
{
    radio_parser_t p;
    ASSERT_TRUE(radio_parser_init(&p, RADIO_ROLE_HOST, kTeam, 0));
    int accepted = 0;
    for (uint8_t id = 0; id <= RADIO_ROBOT_ID_MAX; ++id) {
        for (uint8_t team = 0; team <= 1; ++team) {
            radio_feedback_t fb{};
            fb.team = team;
            fb.robot_id = id;
            uint8_t f[RADIO_FEEDBACK_BYTES];
            ASSERT_EQ(radio_encode_feedback(&fb, f), RADIO_OK);
            for (uint8_t b : f) {
                radio_feedback_t got;
                if (radio_parser_feed_feedback(&p, b, &got)) {
                    ++accepted;
                    EXPECT_EQ(got.team, kTeam);
                    EXPECT_EQ(got.robot_id, id);
                }
            }
        }
    }
    EXPECT_EQ(accepted, 16);
    radio_counters_t c;
    radio_parser_counters(&p, &c);
    EXPECT_EQ(c.other_robot, 16u);
}

TEST(RadioParser, InitRefusesRobotId16)
{
    radio_parser_t p;
    EXPECT_FALSE(radio_parser_init(&p, RADIO_ROLE_ROBOT, 0, 16));
    radio_command_t c{};
    for (uint8_t b : encode(body_command(0, 0, 0))) {
        EXPECT_FALSE(radio_parser_feed_command(&p, b, &c));
    }
}

TEST(RadioRx, StopsExactlyAfter100MillisecondsWithoutACommandAcrossTheTimeWrap)
{
    radio_rx_t rx;
    const radio_rx_config_t cfg{kTeam, kId, 0};
    ASSERT_TRUE(radio_rx_init(&rx, &cfg));
    const uint32_t t0 = 0xFFFFFF00u; // the microsecond counter wraps 256 us later
    radio_command_t now{};
    radio_rx_command(&rx, t0, &now);
    EXPECT_EQ(now.mode, RADIO_MODE_STOP); // nothing received yet
    const auto f = encode(body_command(1000, 0, 0));
    EXPECT_EQ(radio_rx_feed(&rx, f.data(), f.size(), t0), 1u);
    radio_rx_command(&rx, t0 + 100000u, &now);
    EXPECT_EQ(now.mode, RADIO_MODE_BODY);
    EXPECT_EQ(now.vx_mm_s, 1000);
    EXPECT_TRUE(radio_rx_active(&rx, t0 + 100000u));
    EXPECT_FALSE(radio_rx_active(&rx, t0 + 100001u));
    radio_rx_command(&rx, t0 + 100001u, &now);
    EXPECT_EQ(now.mode, RADIO_MODE_STOP);
    EXPECT_EQ(now.vx_mm_s, 0);
    EXPECT_FALSE(now.charge_enable);
    // Once expired, it stays expired even when the counter comes round again.
    EXPECT_EQ(radio_rx_feed(&rx, nullptr, 0, t0 + 100001u), 0u);
    EXPECT_FALSE(radio_rx_active(&rx, t0)); // t0 + 2^32
}

TEST(RadioRx, AFrameForAnotherRobotDoesNotRefreshTheTimeout)
{
    radio_rx_t rx;
    const radio_rx_config_t cfg{kTeam, kId, 50000u};
    ASSERT_TRUE(radio_rx_init(&rx, &cfg));
    auto f = encode(body_command(1000, 0, 0));
    radio_rx_feed(&rx, f.data(), f.size(), 0u);
    radio_command_t other = body_command(-1000, 0, 0);
    other.robot_id = 3;
    f = encode(other);
    EXPECT_EQ(radio_rx_feed(&rx, f.data(), f.size(), 40000u), 0u);
    radio_command_t now{};
    radio_rx_command(&rx, 40000u, &now);
    EXPECT_EQ(now.vx_mm_s, 1000);
    EXPECT_FALSE(radio_rx_active(&rx, 50001u));
}

TEST(RadioRx, AFrameRepeatedEvery10msWithTheSameSequenceStopsTheRobotAfter100ms)
{
    radio_rx_t rx;
    const radio_rx_config_t cfg{kTeam, kId, 0};
    ASSERT_TRUE(radio_rx_init(&rx, &cfg));
    const auto f = encode(body_command(1000, 0, 0, 42));
    EXPECT_EQ(radio_rx_feed(&rx, f.data(), f.size(), 0u), 1u);
    for (uint32_t t = 10000u; t <= 10000000u; t += 10000u) {
        EXPECT_EQ(radio_rx_feed(&rx, f.data(), f.size(), t), 0u) << t; // a repeat is not new
        EXPECT_EQ(radio_rx_active(&rx, t), t <= 100000u) << t;
    }
    EXPECT_EQ(rx.repeated, 1000u);
    // The next sequence number is a new command again.
    const auto g = encode(body_command(1000, 0, 0, 43));
    EXPECT_EQ(radio_rx_feed(&rx, g.data(), g.size(), 10010000u), 1u);
    EXPECT_TRUE(radio_rx_active(&rx, 10010000u));
}

TEST(RadioTelemetry, EncodeDecodeRoundTripsAndTheHostParserCountsItWithoutTakingItForFeedback)
{
    radio_telemetry_t t{};
    t.team = RADIO_TEAM_YELLOW;
    t.robot_id = 15;
    t.motor_faults[0] = 0x03FFu;
    t.kicker_faults = 0xFFu;
    t.radio_rejected = 0xFFFFu;
    t.radio_bytes_lost = 1u;
    t.radio_timeouts = 2u;
    t.kicker_rejected = 3u;
    t.kicker_bytes_lost = 4u;
    t.kicker_link_losses = 5u;
    t.tick_overruns = 6u;
    t.radio_repeated = 7u;
    std::vector<uint8_t> f(RADIO_TELEMETRY_BYTES);
    ASSERT_EQ(radio_encode_telemetry(&t, f.data()), RADIO_OK);
    EXPECT_LE(RADIO_TELEMETRY_BYTES, RADIO_PAYLOAD_BYTES);
    radio_telemetry_t u{};
    ASSERT_EQ(radio_decode_telemetry(f.data(), f.size(), &u), RADIO_OK);
    EXPECT_EQ(std::memcmp(&t, &u, sizeof t), 0);
    radio_feedback_t fb;
    EXPECT_EQ(radio_decode_feedback(f.data(), f.size(), &fb), RADIO_BAD_FRAME);
    radio_parser_t host;
    ASSERT_TRUE(radio_parser_init(&host, RADIO_ROLE_HOST, RADIO_TEAM_YELLOW, 0));
    for (uint8_t b : f) {
        EXPECT_FALSE(radio_parser_feed_feedback(&host, b, &fb));
    }
    radio_counters_t rc;
    radio_parser_counters(&host, &rc);
    EXPECT_EQ(rc.telemetry, 1u);
    EXPECT_EQ(rc.accepted, 0u);
    EXPECT_EQ(radio_decode_telemetry(host.framer.buf, host.framer.frame_len, &u), RADIO_OK);
    t.motor_faults[2] = 0x0400u; // an undefined motor fault bit
    EXPECT_EQ(radio_encode_telemetry(&t, f.data()), RADIO_BAD_FIELD);
}

TEST(RadioFeedback, ClampKeepsMeasuredValuesInsideTheDecodableRange)
{
    radio_feedback_t fb{};
    fb.vx_mm_s = 32000;
    fb.omega_mrad_s = -32000;
    fb.wheel_crad_s[1] = -32768;
    fb.battery_mv = 30000;
    fb.capacitor_v = 255;
    fb.fault_flags = 0xFFFF;
    fb.status = 0xFF;
    radio_feedback_clamp(&fb);
    uint8_t f[RADIO_FEEDBACK_BYTES];
    EXPECT_EQ(radio_encode_feedback(&fb, f), RADIO_OK);
    EXPECT_EQ(fb.vx_mm_s, RADIO_VXY_MAX_MM_S);
    EXPECT_EQ(fb.fault_flags, RADIO_FAULT_ALL);
}

} // namespace
