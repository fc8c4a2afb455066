#include <gtest/gtest.h>

#include "host_ai/radio/radio_link.hpp"

extern "C" {
#include "robot/radio.h"
}

namespace skuba::ai {
namespace {

TEST(RadioLink, ACommandDecodesOnTheRobotToTheSameValuesInMillimetresPerSecond)
{
    RadioLink link(RADIO_TEAM_BLUE);
    RadioCommand cmd;
    cmd.robot_id = 7;
    cmd.vx_m_s = 1.2344;
    cmd.vy_m_s = -0.5;
    cmd.omega_rad_s = 3.0;
    cmd.dribbler_rpm = 8000;
    cmd.kick = KickKind::Chip;
    cmd.kick_power = 0.5;
    const auto f = link.encode(cmd, 1234);
    EXPECT_EQ(f.length, static_cast<int16_t>(RADIO_COMMAND_BYTES));
    EXPECT_EQ(f.robot_id, 7);
    EXPECT_EQ(f.direction, static_cast<int>(skuba::radio_frame_t::DIR_HOST_TO_ROBOT));
    // The robot's byte-fed parser accepts it.
    radio_parser_t p;
    ASSERT_TRUE(radio_parser_init(&p, RADIO_ROLE_ROBOT, RADIO_TEAM_BLUE, 7));
    radio_command_t c;
    bool done = false;
    for (uint8_t b : f.payload) {
        done = radio_parser_feed_command(&p, b, &c);
    }
    ASSERT_TRUE(done);
    EXPECT_EQ(c.mode, RADIO_MODE_BODY);
    EXPECT_EQ(c.vx_mm_s, 1234);
    EXPECT_EQ(c.vy_mm_s, -500);
    EXPECT_EQ(c.omega_mrad_s, 3000);
    EXPECT_EQ(c.dribbler_rpm, 8000);
    EXPECT_EQ(c.kick_device, RADIO_KICK_CHIP);
    EXPECT_EQ(c.kick_trigger, RADIO_TRIGGER_BREAKBEAM);
    EXPECT_EQ(c.kick_power, 128u);
    EXPECT_TRUE(c.charge_enable);
}

TEST(RadioLink, SequenceNumbersCountPerRobotAndValuesAreClampedToTheProtocolRange)
{
    RadioLink link(RADIO_TEAM_YELLOW);
    RadioCommand a;
    a.robot_id = 1;
    a.vx_m_s = 99.0; // beyond +-5 m/s
    RadioCommand b;
    b.robot_id = 2;
    radio_command_t c;
    ASSERT_EQ(radio_decode_command(link.encode(a, 0).payload.data(), RADIO_COMMAND_BYTES, &c), RADIO_OK);
    EXPECT_EQ(c.sequence, 0u);
    EXPECT_EQ(c.vx_mm_s, RADIO_VXY_MAX_MM_S);
    ASSERT_EQ(radio_decode_command(link.encode(b, 0).payload.data(), RADIO_COMMAND_BYTES, &c), RADIO_OK);
    EXPECT_EQ(c.sequence, 0u);
    ASSERT_EQ(radio_decode_command(link.encode(a, 0).payload.data(), RADIO_COMMAND_BYTES, &c), RADIO_OK);
    EXPECT_EQ(c.sequence, 1u);
    EXPECT_EQ(link.sent(), 3u);
    a.robot_id = 16;
    EXPECT_THROW(link.encode(a, 0), std::invalid_argument);
}

TEST(RadioLink, FeedbackDecodesToVoltsAndMetresPerSecondAndOtherTeamsAreIgnored)
{
    radio_feedback_t fb{};
    fb.team = RADIO_TEAM_BLUE;
    fb.robot_id = 3;
    fb.ack_sequence = 200;
    fb.wheel_crad_s[2] = -4500;
    fb.vx_mm_s = 1500;
    fb.battery_mv = 15200;
    fb.capacitor_v = 180;
    fb.status = RADIO_STATUS_BALL;
    fb.fault_flags = RADIO_FAULT_HALL;
    skuba::radio_frame_t f;
    f.payload.resize(RADIO_FEEDBACK_BYTES);
    ASSERT_EQ(radio_encode_feedback(&fb, f.payload.data()), RADIO_OK);
    f.length = static_cast<int16_t>(f.payload.size());
    const auto m = RadioLink(RADIO_TEAM_BLUE).decode_feedback(f);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->robot_id, 3);
    EXPECT_EQ(m->ack_sequence, 200);
    EXPECT_FLOAT_EQ(m->wheel_speed[2], -45.0f);
    EXPECT_FLOAT_EQ(m->vx, 1.5f);
    EXPECT_FLOAT_EQ(m->battery_v, 15.2f);
    EXPECT_FLOAT_EQ(m->capacitor_v, 180.0f);
    EXPECT_TRUE(m->ball_in_beam);
    EXPECT_EQ(m->fault_flags, static_cast<int32_t>(RADIO_FAULT_HALL));
    EXPECT_FALSE(RadioLink(RADIO_TEAM_YELLOW).decode_feedback(f).has_value());
    f.payload[5] ^= 0x40; // corrupted on air
    EXPECT_FALSE(RadioLink(RADIO_TEAM_BLUE).decode_feedback(f).has_value());
}

TEST(RadioLink, AClearFaultsRequestReachesTheRobotAsTheCommandsClearFlag)
{
    RadioLink link(RADIO_TEAM_YELLOW);
    RadioCommand cmd;
    cmd.robot_id = 2;
    cmd.stop = true;
    cmd.clear_faults = true;
    const auto f = link.encode(cmd, 0);
    radio_command_t c;
    ASSERT_EQ(radio_decode_command(f.payload.data(), f.payload.size(), &c), RADIO_OK);
    EXPECT_TRUE(c.clear_faults);
    EXPECT_EQ(c.mode, RADIO_MODE_STOP);
    cmd.clear_faults = false;
    const auto g = link.encode(cmd, 0);
    ASSERT_EQ(radio_decode_command(g.payload.data(), g.payload.size(), &c), RADIO_OK);
    EXPECT_FALSE(c.clear_faults);
}

TEST(RadioLink, ATelemetryFrameDecodesToItsCountersAndIsNoFeedback)
{
    radio_telemetry_t t{};
    t.team = RADIO_TEAM_BLUE;
    t.robot_id = 9;
    t.motor_faults[4] = 0x0100u;
    t.radio_rejected = 1234;
    t.radio_bytes_lost = 7;
    t.kicker_link_losses = 2;
    skuba::radio_frame_t f;
    f.payload.resize(RADIO_TELEMETRY_BYTES);
    ASSERT_EQ(radio_encode_telemetry(&t, f.payload.data()), RADIO_OK);
    f.length = static_cast<int16_t>(f.payload.size());
    const RadioLink link(RADIO_TEAM_BLUE);
    const auto m = link.decode_telemetry(f);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->robot_id, 9);
    EXPECT_EQ(m->motor_faults[4], 0x0100u);
    EXPECT_EQ(m->radio_rejected, 1234u);
    EXPECT_EQ(m->radio_bytes_lost, 7u);
    EXPECT_EQ(m->kicker_link_losses, 2u);
    EXPECT_FALSE(link.decode_feedback(f).has_value());
    EXPECT_FALSE(RadioLink(RADIO_TEAM_YELLOW).decode_telemetry(f).has_value());
}

} // namespace
} // namespace skuba::ai
