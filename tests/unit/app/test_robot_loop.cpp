// The 600 Hz robot loop's supervisor rules, driven tick by tick with encoded radio
// frames and a robot standing still (valid hall state, encoders at rest, 14.8 V).
#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <vector>

extern "C" {
#include "app/robot.h"
}

namespace {

constexpr uint8_t kTeam = RADIO_TEAM_YELLOW;
constexpr uint8_t kId = 4;
constexpr uint32_t kTickUs = 1667; // 600 Hz, rounded

class RobotLoop : public ::testing::Test {
protected:
    void SetUp() override { boot(1000u); }

    void boot(time_us_t t0)
    {
        now_ = t0;
        robot_config_t cfg;
        robot_config_default(&cfg, kTeam, kId);
        ASSERT_TRUE(robot_init(&robot_, &cfg, now_));
        std::memset(&in_, 0, sizeof in_);
        for (auto &h : in_.hall) {
            h.hall = 0x1; // a valid state, not moving
        }
        for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
            in_.adc[HAL_ADC_CURRENT_0 + m] = HAL_ADC_CURRENT_ZERO;
        }
        set_battery(14800);
    }

    void set_battery(int mv)
    {
        in_.adc[HAL_ADC_BATTERY] = static_cast<uint16_t>(mv / HAL_ADC_BATTERY_MV_PER_COUNT);
    }

    radio_command_t body(int vx_mm_s, uint8_t seq, uint8_t id = kId)
    {
        radio_command_t c;
        radio_command_stop(&c, kTeam, id);
        c.sequence = seq;
        c.mode = RADIO_MODE_BODY;
        c.vx_mm_s = static_cast<int16_t>(vx_mm_s);
        return c;
    }

    // One tick, optionally with a command frame arriving on the radio.
    robot_outputs_t tick(const radio_command_t *cmd = nullptr)
    {
        std::array<uint8_t, RADIO_COMMAND_BYTES> frame{};
        in_.now_us = now_;
        in_.radio_rx = nullptr;
        in_.radio_rx_len = 0;
        if (cmd) {
            EXPECT_EQ(radio_encode_command(cmd, frame.data()), RADIO_OK);
            in_.radio_rx = frame.data();
            in_.radio_rx_len = frame.size();
        }
        robot_outputs_t out;
        robot_step(&robot_, &in_, &out);
        now_ += kTickUs;
        return out;
    }

    // Ticks for `ms` milliseconds with a fresh command every 10 ticks (60 Hz).
    robot_outputs_t run(int ms, int vx_mm_s)
    {
        robot_outputs_t out{};
        const int ticks = ms * 600 / 1000;
        for (int k = 0; k < ticks; ++k) {
            if (k % 10 == 0) {
                const radio_command_t c = body(vx_mm_s, seq_++);
                out = tick(&c);
            } else {
                out = tick();
            }
        }
        return out;
    }

    static bool all_off(const robot_outputs_t &o)
    {
        for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
            if (o.drive[m] != HAL_DRIVE_OFF || o.duty_clocks[m] != 0u) {
                return false;
            }
        }
        return true;
    }

    static kicker_command_t kicker_frame(const robot_outputs_t &o)
    {
        kicker_command_t k{};
        EXPECT_EQ(o.kicker_tx_len, KLINK_COMMAND_BYTES);
        EXPECT_EQ(klink_decode_command(o.kicker_tx, o.kicker_tx_len, &k), KLINK_OK);
        return k;
    }

    robot_t robot_{};
    robot_inputs_t in_{};
    time_us_t now_ = 0;
    uint8_t seq_ = 1;
};

TEST_F(RobotLoop, BootsDisarmedWithEveryMotorOffUntilTheFirstValidCommand)
{
    int feedbacks = 0;
    int telemetry = 0;
    int since_feedback = 0;
    for (int k = 0; k < 600; ++k) {
        const auto out = tick();
        ASSERT_TRUE(all_off(out));
        ++since_feedback;
        // Disarmed, the robot still reports on schedule: feedback every 100 ms,
        // telemetry every 0.5 s.
        radio_feedback_t fb;
        radio_telemetry_t tm;
        if (out.radio_tx_len == RADIO_FEEDBACK_BYTES) {
            ASSERT_EQ(radio_decode_feedback(out.radio_tx, out.radio_tx_len, &fb), RADIO_OK);
            ++feedbacks;
            since_feedback = 0;
        } else if (out.radio_tx_len == RADIO_TELEMETRY_BYTES) {
            ASSERT_EQ(radio_decode_telemetry(out.radio_tx, out.radio_tx_len, &tm), RADIO_OK);
            ++telemetry;
        } else {
            ASSERT_EQ(out.radio_tx_len, 0u);
        }
        ASSERT_LE(since_feedback, 61) << k; // 100 ms = 60 ticks
    }
    EXPECT_EQ(feedbacks, 9);
    EXPECT_EQ(telemetry, 1);
    EXPECT_EQ(robot_.state, ROBOT_DISARMED);
    const auto out = run(100, 1000);
    EXPECT_EQ(robot_.state, ROBOT_RUNNING);
    EXPECT_FALSE(all_off(out));
}

TEST_F(RobotLoop, ForwardBodyVelocityDrivesWheels0And1BackwardAnd2And3Forward)
{
    // wheel_i = -sin(alpha_i) vx / r: alpha = 33, 147 deg give negative speeds, 225, 315 positive.
    const auto out = run(50, 1000);
    EXPECT_EQ(out.drive[0], HAL_DRIVE_REVERSE);
    EXPECT_EQ(out.drive[1], HAL_DRIVE_REVERSE);
    EXPECT_EQ(out.drive[2], HAL_DRIVE_FORWARD);
    EXPECT_EQ(out.drive[3], HAL_DRIVE_FORWARD);
    EXPECT_EQ(out.drive[HAL_MOTOR_DRIBBLER], HAL_DRIVE_OFF);
}

TEST_F(RobotLoop, EachNewCommandGetsOneFeedbackFrameAndADuplicateGetsNone)
{
    const radio_command_t c = body(500, 77);
    auto out = tick(&c);
    ASSERT_EQ(out.radio_tx_len, RADIO_FEEDBACK_BYTES);
    radio_feedback_t fb;
    ASSERT_EQ(radio_decode_feedback(out.radio_tx, out.radio_tx_len, &fb), RADIO_OK);
    EXPECT_EQ(fb.ack_sequence, 77u);
    EXPECT_EQ(fb.team, kTeam);
    EXPECT_EQ(fb.robot_id, kId);
    EXPECT_EQ(fb.battery_mv, 14800u);
    out = tick(&c); // the radio delivered the same frame twice
    EXPECT_EQ(out.radio_tx_len, 0u);
}

TEST_F(RobotLoop, AFrameForAnotherRobotChangesNothing)
{
    const radio_command_t other = body(1000, 5, kId + 1);
    for (int k = 0; k < 60; ++k) {
        const auto out = tick(&other);
        ASSERT_TRUE(all_off(out));
        ASSERT_EQ(out.radio_tx_len, 0u);
    }
    EXPECT_EQ(robot_.state, ROBOT_DISARMED);
}

TEST_F(RobotLoop, RadioSilenceBrakesAfter100msAndDischargesTheKickerAfter1sAcrossTheClockWrap)
{
    boot(0xFFFFFFFFu - 400000u); // the microsecond counter wraps 0.4 s into the silence
    run(200, 1000);
    ASSERT_EQ(robot_.state, ROBOT_RUNNING);
    const time_us_t last = robot_.radio.last_rx_us;
    robot_outputs_t out{};
    while (time_elapsed_us(now_, last) < 100000u - kTickUs) {
        out = tick();
        ASSERT_EQ(robot_.state, ROBOT_RUNNING);
    }
    while (time_elapsed_us(now_, last) < 100000u) {
        out = tick();
    }
    out = tick();
    EXPECT_EQ(robot_.state, ROBOT_BRAKING);
    EXPECT_TRUE(robot_faults(&robot_, now_) & RADIO_FAULT_COMMAND_TIMEOUT);
    // Braking: the wheels are held at zero speed, the dribbler is off, no discharge yet.
    EXPECT_EQ(robot_.motor_out[0].state, robot_.motor_out[1].state);
    EXPECT_FALSE(kicker_frame(out).discharge);
    while (time_elapsed_us(now_, last) < 1000000u) {
        out = tick();
    }
    out = tick();
    EXPECT_EQ(robot_.state, ROBOT_IDLE);
    EXPECT_TRUE(all_off(out));
    EXPECT_TRUE(kicker_frame(out).discharge);
    EXPECT_FALSE(kicker_frame(out).charge_enable);
    // A new command brings it back.
    run(50, 1000);
    EXPECT_EQ(robot_.state, ROBOT_RUNNING);
}

TEST_F(RobotLoop, BatteryBelow13p2VFor500msLatchesTheCutOffButAShortSagDoesNot)
{
    run(100, 1000);
    set_battery(12800);
    run(300, 1000); // a 0.3 s sag under load
    set_battery(14000);
    run(100, 1000);
    EXPECT_EQ(robot_.state, ROBOT_RUNNING);
    set_battery(12800);
    const auto out = run(520, 1000);
    EXPECT_EQ(robot_.state, ROBOT_BATTERY);
    EXPECT_TRUE(all_off(out));
    EXPECT_TRUE(kicker_frame(out).discharge);
    set_battery(16000); // latched until power-up
    EXPECT_TRUE(all_off(run(200, 1000)));
    EXPECT_TRUE(robot_faults(&robot_, now_) & RADIO_FAULT_BATTERY_LOW);
}

TEST_F(RobotLoop, EstopStopsEverythingUntilReleasedAndAStopCommandArrives)
{
    run(100, 1000);
    in_.estop = true;
    auto out = run(100, 1000);
    EXPECT_EQ(robot_.state, ROBOT_ESTOP);
    EXPECT_TRUE(all_off(out));
    EXPECT_TRUE(kicker_frame(out).discharge);
    in_.estop = false;
    out = run(100, 1000); // released, but motion commands do not re-arm
    EXPECT_EQ(robot_.state, ROBOT_ESTOP);
    EXPECT_TRUE(all_off(out));
    radio_command_t stop;
    radio_command_stop(&stop, kTeam, kId);
    stop.sequence = seq_++;
    tick(&stop);
    EXPECT_EQ(robot_.state, ROBOT_RUNNING);
    EXPECT_FALSE(all_off(run(50, 1000)));
}

TEST_F(RobotLoop, AKickRequestIsSentOncePerCommandWithANewKickId)
{
    run(50, 0);
    radio_command_t c = body(0, seq_++);
    c.kick_device = RADIO_KICK_STRAIGHT;
    c.kick_trigger = RADIO_TRIGGER_BREAKBEAM;
    c.kick_power = 255;
    c.charge_enable = true;
    const auto first = kicker_frame(tick(&c));
    EXPECT_EQ(first.action, KLINK_ACTION_KICK);
    EXPECT_TRUE(first.on_breakbeam);
    EXPECT_TRUE(first.charge_enable);
    EXPECT_EQ(first.pulse_us, KLINK_PULSE_MAX_US);
    const auto again = kicker_frame(tick()); // the same request: the same kick id
    EXPECT_EQ(again.kick_id, first.kick_id);
    c.sequence = seq_++;
    c.kick_device = RADIO_KICK_CHIP;
    const auto next = kicker_frame(tick(&c));
    EXPECT_NE(next.kick_id, first.kick_id);
    EXPECT_EQ(next.action, KLINK_ACTION_CHIP);
}

TEST_F(RobotLoop, AWheelWithAnInvalidHallStateStopsAloneAndIsReported)
{
    run(100, 1000);
    in_.hall[2].hall = 0x0;
    in_.hall[2].invalid_hall = true;
    const auto out = run(50, 1000);
    EXPECT_EQ(out.drive[2], HAL_DRIVE_OFF);
    EXPECT_NE(out.drive[0], HAL_DRIVE_OFF);
    EXPECT_NE(out.drive[3], HAL_DRIVE_OFF);
    EXPECT_TRUE(robot_faults(&robot_, now_) & RADIO_FAULT_HALL);
}

TEST_F(RobotLoop, ATickOverrunIsReportedInTheNextFeedbackFrame)
{
    run(50, 0);
    in_.tick_overruns = 1;
    const radio_command_t c = body(0, seq_++);
    const auto out = tick(&c);
    radio_feedback_t fb;
    ASSERT_EQ(radio_decode_feedback(out.radio_tx, out.radio_tx_len, &fb), RADIO_OK);
    EXPECT_TRUE(fb.fault_flags & RADIO_FAULT_TICK_OVERRUN);
    const radio_command_t c2 = body(0, seq_++);
    const auto out2 = tick(&c2);
    ASSERT_EQ(radio_decode_feedback(out2.radio_tx, out2.radio_tx_len, &fb), RADIO_OK);
    EXPECT_FALSE(fb.fault_flags & RADIO_FAULT_TICK_OVERRUN);
}

TEST_F(RobotLoop, TheSameFrameRepeatedEvery10msStopsTheWheelsAfter100msAndTurnsThemOffAfter1s)
{
    // A stuck base station: one frame, sent again and again.
    const radio_command_t c = body(1000, seq_++);
    const time_us_t t0 = now_;
    robot_outputs_t out{};
    for (int k = 0; k < 6000; ++k) { // 10 s
        out = tick(k % 6 == 0 ? &c : nullptr);
        const uint32_t t = time_elapsed_us(now_ - kTickUs, t0);
        if (t <= 100000u) {
            ASSERT_EQ(robot_.state, ROBOT_RUNNING) << t;
        } else if (t > 100000u + kTickUs && t < 1000000u) {
            ASSERT_EQ(robot_.state, ROBOT_BRAKING) << t;
        } else if (t > 1000000u + kTickUs) {
            ASSERT_EQ(robot_.state, ROBOT_IDLE) << t;
            ASSERT_TRUE(all_off(out)) << t;
        }
    }
    EXPECT_GE(robot_.radio.repeated, 900u);
    EXPECT_EQ(robot_.radio_timeouts, 1u);
}

TEST_F(RobotLoop, RadioSilenceOf2To32MicrosecondsNeverReenablesAWheel)
{
    run(200, 1000);
    ASSERT_EQ(robot_.state, ROBOT_RUNNING);
    // 0.1 s per step past the counter's wrap (2^32 us = 71.6 min) and 2 s beyond.
    for (uint64_t t = 0; t < (1ull << 32) + 2000000ull; t += 100000u) {
        const auto out = tick();
        now_ += 100000u - kTickUs;
        if (t > 1100000u) {
            ASSERT_EQ(robot_.state, ROBOT_IDLE) << t;
            ASSERT_TRUE(all_off(out)) << t;
            ASSERT_TRUE(kicker_frame(out).discharge) << t;
        }
    }
    run(50, 1000); // a new command brings it back
    EXPECT_EQ(robot_.state, ROBOT_RUNNING);
}

TEST_F(RobotLoop, AClearFaultsCommandRestartsAWheelWhoseHallFaultIsGoneAndNotOneWhoseCauseStays)
{
    run(100, 1000);
    in_.hall[2].hall = 0x0; // an invalid hall state for one tick latches the fault
    in_.hall[2].invalid_hall = true;
    run(50, 1000);
    in_.hall[2].hall = 0x1;
    in_.hall[2].invalid_hall = false;
    auto out = run(100, 1000);
    ASSERT_EQ(out.drive[2], HAL_DRIVE_OFF); // latched after the cause went away
    radio_command_t c = body(1000, seq_++);
    c.clear_faults = true;
    tick(&c);
    out = run(50, 1000);
    EXPECT_NE(out.drive[2], HAL_DRIVE_OFF);
    EXPECT_FALSE(robot_faults(&robot_, now_) & RADIO_FAULT_HALL);
    // With the cause still there the fault comes back at once.
    in_.hall[1].hall = 0x7;
    run(50, 1000);
    c.sequence = seq_++;
    tick(&c);
    out = run(50, 1000);
    EXPECT_EQ(out.drive[1], HAL_DRIVE_OFF);
    EXPECT_TRUE(robot_faults(&robot_, now_) & RADIO_FAULT_HALL);
}

TEST_F(RobotLoop, AClearFaultsCommandRaisesTheKickerLinksClearFlagForTwoTicks)
{
    run(50, 0);
    EXPECT_FALSE(kicker_frame(tick()).clear_faults);
    radio_command_t c = body(0, seq_++);
    c.clear_faults = true;
    EXPECT_TRUE(kicker_frame(tick(&c)).clear_faults);
    EXPECT_TRUE(kicker_frame(tick()).clear_faults);
    EXPECT_FALSE(kicker_frame(tick()).clear_faults); // falls again: the next clear is an edge
}

TEST_F(RobotLoop, TelemetryEvery500msCarriesLatchedFaultsRejectedFramesAndLostBytes)
{
    run(100, 1000);
    in_.hall[3].hall = 0x0;
    in_.radio_rx_dropped = 17;
    in_.kicker_rx_dropped = 3;
    auto bad = body(1000, seq_++);
    std::array<uint8_t, RADIO_COMMAND_BYTES> f{};
    ASSERT_EQ(radio_encode_command(&bad, f.data()), RADIO_OK);
    f[10] ^= 0x01u; // a flipped bit: CRC
    in_.radio_rx = f.data();
    in_.radio_rx_len = f.size();
    in_.now_us = now_;
    robot_outputs_t out;
    robot_step(&robot_, &in_, &out);
    now_ += kTickUs;
    radio_telemetry_t tm{};
    bool got = false;
    for (int k = 0; k < 400 && !got; ++k) {
        out = run(0, 0);
        out = tick();
        got = out.radio_tx_len == RADIO_TELEMETRY_BYTES &&
              radio_decode_telemetry(out.radio_tx, out.radio_tx_len, &tm) == RADIO_OK;
    }
    ASSERT_TRUE(got);
    EXPECT_EQ(tm.team, kTeam);
    EXPECT_EQ(tm.robot_id, kId);
    EXPECT_TRUE(tm.motor_faults[3] & MOTOR_FAULT_HALL_INVALID);
    EXPECT_EQ(tm.motor_faults[0], 0u);
    EXPECT_EQ(tm.radio_rejected, 1u);
    EXPECT_EQ(tm.radio_bytes_lost, 17u);
    EXPECT_EQ(tm.kicker_bytes_lost, 3u);
    EXPECT_EQ(tm.radio_timeouts, 1u); // the commands stopped
}

TEST_F(RobotLoop, AWheelHeldAtSaturatedDutyWithoutTurningReportsAWheelStall)
{
    // The sensors stand still (a blocked robot): 1 m/s asks for 21-28 rad/s per wheel.
    run(1000, 1000);
    EXPECT_TRUE(robot_faults(&robot_, now_) & RADIO_FAULT_WHEEL_STALL);
    EXPECT_TRUE(robot_.motor_out[0].faults & MOTOR_FAULT_STALL);
}

} // namespace
