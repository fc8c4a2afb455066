// Kicker link: codec round trips, each rejection reason counted, resynchronisation,
// link-loss detection on both ends (wrap-safe), and the main-board driver's framing.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

extern "C" {
#include "kicker/link.h"
}

namespace {

kicker_command_t kick_command(uint8_t seq = 3)
{
    kicker_command_t c{};
    c.sequence = seq;
    c.charge_enable = true;
    c.on_breakbeam = true;
    c.target_v = 220;
    c.action = KLINK_ACTION_CHIP;
    c.kick_id = 9;
    c.pulse_us = 4500;
    return c;
}

std::vector<uint8_t> encode(const kicker_command_t &c)
{
    std::vector<uint8_t> f(KLINK_COMMAND_BYTES);
    EXPECT_EQ(klink_encode_command(&c, f.data()), KLINK_OK);
    return f;
}

kicker_status_t status_example()
{
    kicker_status_t s{};
    s.ack_sequence = 77;
    s.state = KICKER_STATE_READY;
    s.flags = KLINK_STATUS_BALL | KLINK_STATUS_READY | KLINK_STATUS_LINK_OK;
    s.cap_dv = 2493;
    s.faults = KICKER_FAULT_KICK_REFUSED;
    s.last_kick_id = 8;
    return s;
}

int feed_kicker(klink_parser_t &p, const std::vector<uint8_t> &bytes, kicker_command_t *last = nullptr)
{
    int n = 0;
    for (uint8_t b : bytes) {
        kicker_command_t c;
        if (klink_feed_command(&p, b, &c)) {
            ++n;
            if (last) {
                *last = c;
            }
        }
    }
    return n;
}

klink_counters_t counters(const klink_parser_t &p)
{
    klink_counters_t c;
    klink_parser_counters(&p, &c);
    return c;
}

TEST(KickerLinkCodec, CommandWith4500MicrosecondChipRoundTripsToTheSameBytes)
{
    const auto f = encode(kick_command());
    EXPECT_EQ(f[0], KLINK_SYNC0);
    EXPECT_EQ(f[2], KLINK_COMMAND_BYTES);
    EXPECT_EQ(f[10] | (f[11] << 8), 4500);
    kicker_command_t d;
    ASSERT_EQ(klink_decode_command(f.data(), f.size(), &d), KLINK_OK);
    EXPECT_EQ(d.pulse_us, 4500);
    EXPECT_EQ(d.action, KLINK_ACTION_CHIP);
    EXPECT_TRUE(d.on_breakbeam);
    EXPECT_EQ(encode(d), f);
}

TEST(KickerLinkCodec, StatusAt249VoltsRoundTripsToTheSameBytes)
{
    const kicker_status_t s = status_example();
    uint8_t f[KLINK_STATUS_BYTES], g[KLINK_STATUS_BYTES];
    ASSERT_EQ(klink_encode_status(&s, f), KLINK_OK);
    kicker_status_t d;
    ASSERT_EQ(klink_decode_status(f, sizeof f, &d), KLINK_OK);
    EXPECT_EQ(d.cap_dv, 2493);
    EXPECT_EQ(d.state, KICKER_STATE_READY);
    ASSERT_EQ(klink_encode_status(&d, g), KLINK_OK);
    EXPECT_EQ(0, std::memcmp(f, g, sizeof f));
}

TEST(KickerLinkCodec, EncoderRefusesA10_001MicrosecondPulseAnd251VoltTarget)
{
    uint8_t f[KLINK_COMMAND_BYTES];
    kicker_command_t c = kick_command();
    c.pulse_us = 10001;
    EXPECT_EQ(klink_encode_command(&c, f), KLINK_BAD_FIELD);
    c = kick_command();
    c.target_v = 251;
    EXPECT_EQ(klink_encode_command(&c, f), KLINK_BAD_FIELD);
    c = kick_command();
    c.action = KLINK_ACTION_NONE; // a pulse without an action
    EXPECT_EQ(klink_encode_command(&c, f), KLINK_BAD_FIELD);
    kicker_status_t s = status_example();
    s.state = KICKER_STATE_COUNT;
    uint8_t g[KLINK_STATUS_BYTES];
    EXPECT_EQ(klink_encode_status(&s, g), KLINK_BAD_FIELD);
}

TEST(KickerLinkCodec, PulseFromPowerIsLinearAndCappedAt10Milliseconds)
{
    EXPECT_EQ(klink_pulse_from_power(0, 8000), 0);
    EXPECT_EQ(klink_pulse_from_power(255, 8000), 8000);
    EXPECT_EQ(klink_pulse_from_power(128, 8000), 4016);
    EXPECT_EQ(klink_pulse_from_power(255, 60000), KLINK_PULSE_MAX_US);
}

TEST(KickerLinkParser, RejectsBadLengthVersionTypeAndCrcAndCountsEach)
{
    klink_parser_t p;
    klink_parser_init(&p, KLINK_ROLE_KICKER);
    auto f = encode(kick_command());
    f[2] = KLINK_STATUS_BYTES;
    EXPECT_EQ(feed_kicker(p, f), 0);
    EXPECT_EQ(counters(p).frame.bad_length, 1u);

    f = encode(kick_command());
    f[3] = 2;
    EXPECT_EQ(feed_kicker(p, f), 0);
    EXPECT_EQ(counters(p).frame.bad_version, 1u);

    f = encode(kick_command());
    frame_seal(&klink_command_format, KLINK_TYPE_STATUS, f.data(), KLINK_COMMAND_BYTES);
    EXPECT_EQ(feed_kicker(p, f), 0);
    EXPECT_EQ(counters(p).frame.bad_type, 1u);

    f = encode(kick_command());
    f[7] ^= 0x40;
    EXPECT_EQ(feed_kicker(p, f), 0);
    EXPECT_EQ(counters(p).frame.bad_crc, 1u);
    EXPECT_EQ(feed_kicker(p, encode(kick_command())), 1);
    EXPECT_EQ(counters(p).accepted, 1u);
}

TEST(KickerLinkParser, RejectsOutOfRangeFieldsWithAValidCrcAndCountsEach)
{
    klink_parser_t p;
    klink_parser_init(&p, KLINK_ROLE_KICKER);
    const std::vector<std::pair<size_t, uint8_t>> edits = {
        {6, 0x20},  // reserved flag bit
        {7, 251},   // target voltage
        {8, 3},     // action
        {11, 0x27}, // pulse 0x2794 = 10132 us
    };
    uint32_t expected = 0;
    for (const auto &e : edits) {
        auto f = encode(kick_command());
        f[e.first] = e.second;
        frame_seal(&klink_command_format, KLINK_TYPE_COMMAND, f.data(), KLINK_COMMAND_BYTES);
        EXPECT_EQ(feed_kicker(p, f), 0);
        EXPECT_EQ(counters(p).bad_field, ++expected);
    }
}

TEST(KickerLinkParser, ResynchronisesAfterGarbageAndInsideABrokenFrameAtEveryOffset)
{
    const auto good = encode(kick_command(5));
    for (size_t n = 0; n <= 40; ++n) {
        klink_parser_t p;
        klink_parser_init(&p, KLINK_ROLE_KICKER);
        std::vector<uint8_t> bytes;
        uint32_t x = static_cast<uint32_t>(n) * 7919u + 3u;
        for (size_t i = 0; i < n; ++i) {
            x = x * 1103515245u + 12345u;
            bytes.push_back(static_cast<uint8_t>(x >> 16));
        }
        bytes.insert(bytes.end(), good.begin(), good.end());
        EXPECT_EQ(feed_kicker(p, bytes), 1) << n << " garbage bytes";
    }
    for (size_t cut = 1; cut < good.size(); ++cut) {
        klink_parser_t p;
        klink_parser_init(&p, KLINK_ROLE_KICKER);
        std::vector<uint8_t> bytes(good.begin(), good.begin() + static_cast<long>(cut));
        bytes.insert(bytes.end(), good.begin(), good.end());
        EXPECT_EQ(feed_kicker(p, bytes), 1) << "cut at " << cut;
    }
}

TEST(KickerLinkRx, KickerSideDeclaresTheLinkLost50MillisecondsAfterTheLastCommandAcrossTheWrap)
{
    klink_rx_t rx;
    klink_rx_init(&rx, 0);
    const uint32_t t0 = 0xFFFFF000u;
    EXPECT_FALSE(klink_rx_ok(&rx, t0));
    const auto f = encode(kick_command());
    EXPECT_EQ(klink_rx_feed(&rx, f.data(), f.size(), t0), 1u);
    EXPECT_TRUE(klink_rx_ok(&rx, t0 + 50000u));
    EXPECT_FALSE(klink_rx_ok(&rx, t0 + 50001u));
    klink_rx_feed(&rx, nullptr, 0, t0 + 50001u);
    EXPECT_FALSE(klink_rx_ok(&rx, t0)); // stays lost when the counter comes round
}

struct MainBoard {
    kicker_driver_t d;
    MainBoard()
    {
        kicker_driver_config_t cfg{0};
        kicker_driver_init(&d, &cfg);
    }
    std::vector<uint8_t> step(uint32_t now, const std::vector<uint8_t> &rx, const kicker_request_t &req)
    {
        std::vector<uint8_t> tx(KLINK_COMMAND_BYTES);
        tx.resize(kicker_driver_step(&d, now, rx.data(), rx.size(), &req, tx.data()));
        return tx;
    }
};

std::vector<uint8_t> status_bytes(const kicker_status_t &s)
{
    std::vector<uint8_t> f(KLINK_STATUS_BYTES);
    EXPECT_EQ(klink_encode_status(&s, f.data()), KLINK_OK);
    return f;
}

TEST(KickerDriver, SendsOneCommandFramePerTickWithARunningSequence)
{
    MainBoard m;
    kicker_request_t req{};
    req.charge_enable = true;
    req.target_v = 200;
    for (uint32_t i = 0; i < 300; ++i) {
        const auto tx = m.step(i * 1667u, {}, req);
        ASSERT_EQ(tx.size(), KLINK_COMMAND_BYTES);
        kicker_command_t c;
        ASSERT_EQ(klink_decode_command(tx.data(), tx.size(), &c), KLINK_OK);
        EXPECT_EQ(c.sequence, static_cast<uint8_t>(i));
        EXPECT_TRUE(c.charge_enable);
        EXPECT_EQ(c.target_v, 200);
    }
}

TEST(KickerDriver, ANewKickRequestAdvancesTheKickIdOnceAndRepeatsItUntilCancelled)
{
    MainBoard m;
    kicker_request_t req{};
    req.action = KLINK_ACTION_KICK;
    req.pulse_us = 3000;
    req.new_kick = true;
    kicker_command_t c;
    auto tx = m.step(0, {}, req);
    ASSERT_EQ(klink_decode_command(tx.data(), tx.size(), &c), KLINK_OK);
    const uint8_t id = c.kick_id;
    req.new_kick = false;
    tx = m.step(1667, {}, req);
    ASSERT_EQ(klink_decode_command(tx.data(), tx.size(), &c), KLINK_OK);
    EXPECT_EQ(c.kick_id, id);
    EXPECT_EQ(c.pulse_us, 3000);
    req.action = KLINK_ACTION_NONE; // cancel: the pulse width is not sent
    tx = m.step(3333, {}, req);
    ASSERT_EQ(klink_decode_command(tx.data(), tx.size(), &c), KLINK_OK);
    EXPECT_EQ(c.action, KLINK_ACTION_NONE);
    EXPECT_EQ(c.pulse_us, 0);
}

TEST(KickerDriver, InvalidRequestSendsNothing)
{
    MainBoard m;
    kicker_request_t req{};
    req.target_v = 251;
    EXPECT_TRUE(m.step(0, {}, req).empty());
}

TEST(KickerDriver, MainSideDeclaresTheLinkLost50MillisecondsAfterTheLastStatusAndCountsTheLoss)
{
    MainBoard m;
    const kicker_request_t req{};
    const uint32_t t0 = 0xFFFF0000u;
    EXPECT_FALSE(kicker_driver_link_ok(&m.d, t0));
    m.step(t0, status_bytes(status_example()), req);
    EXPECT_TRUE(kicker_driver_link_ok(&m.d, t0));
    EXPECT_EQ(m.d.status.cap_dv, 2493);
    m.step(t0 + 50000u, {}, req);
    EXPECT_TRUE(kicker_driver_link_ok(&m.d, t0 + 50000u));
    m.step(t0 + 50001u, {}, req);
    EXPECT_FALSE(kicker_driver_link_ok(&m.d, t0 + 50001u));
    EXPECT_EQ(m.d.link_losses, 1u);
    m.step(t0 + 60000u, status_bytes(status_example()), req);
    EXPECT_TRUE(kicker_driver_link_ok(&m.d, t0 + 60000u));
}

} // namespace
