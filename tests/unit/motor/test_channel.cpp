// Motor supervisor and the per-motor channel: faults, safe-off, HAL compatibility.
#include <gtest/gtest.h>

#include "motor_plant.hpp"

extern "C" {
#include "motor/motor_supervisor.h"
#include "skuba/hal.h"
}

using namespace skuba_test;

TEST(MotorChannel, ConstantsAndDriveValuesMatchTheHalContract)
{
    EXPECT_EQ(PWM_PERIOD_CLOCKS, HAL_PWM_PERIOD_CLOCKS);
    EXPECT_EQ(PWM_DEADTIME_DEFAULT_CLOCKS, HAL_DEADTIME_DEFAULT_CLOCKS);
    EXPECT_EQ(MOTOR_TICK_HZ, HAL_TICK_HZ);
    EXPECT_EQ(MOTOR_ADC_CURRENT_ZERO, HAL_ADC_CURRENT_ZERO);
    EXPECT_EQ(MOTOR_ADC_CURRENT_MA_PER_COUNT, HAL_ADC_CURRENT_MA_PER_COUNT);
    EXPECT_EQ(MOTOR_ADC_MAX, HAL_ADC_MAX);
    EXPECT_EQ(static_cast<int>(MOTOR_DRIVE_OFF), static_cast<int>(HAL_DRIVE_OFF));
    EXPECT_EQ(static_cast<int>(MOTOR_DRIVE_FORWARD), static_cast<int>(HAL_DRIVE_FORWARD));
    EXPECT_EQ(static_cast<int>(MOTOR_DRIVE_REVERSE), static_cast<int>(HAL_DRIVE_REVERSE));
    static_assert(sizeof(hal_hall_t::hall) == sizeof(motor_channel_input_t::hall), "hall");
    static_assert(sizeof(hal_hall_t::edges) == sizeof(motor_channel_input_t::hall_edges), "edges");
    static_assert(sizeof(hal_encoder_t::count) == sizeof(motor_channel_input_t::encoder_count), "count");
}

TEST(MotorSupervisor, TransitionTableMatchesTheDocumentedOneForEveryStateAndEvent)
{
    const motor_sup_state_t D = MOTOR_SUP_DISABLED, E = MOTOR_SUP_ENABLED, F = MOTOR_SUP_FAULT;
    const motor_sup_state_t expected[3][5] = {
        {D, F, D, D, E}, // DISABLED: none fault clear disable enable
        {E, F, E, D, E}, // ENABLED
        {F, F, D, F, F}, // FAULT
    };
    for (int s = 0; s < 3; ++s)
        for (int e = 0; e < 5; ++e)
            EXPECT_EQ(
                motor_supervisor_next(static_cast<motor_sup_state_t>(s), static_cast<motor_sup_event_t>(e)),
                expected[s][e])
                << s << " " << e;
    EXPECT_EQ(motor_supervisor_next(static_cast<motor_sup_state_t>(7), MOTOR_SUP_EV_NONE), F);
}

TEST(MotorSupervisor, AFaultLatchesAndAClearNeedsTheFaultGoneAndThenAFreshEnable)
{
    motor_supervisor_t s;
    motor_supervisor_init(&s);
    EXPECT_FALSE(motor_supervisor_step(&s, false, false, 0));
    EXPECT_TRUE(motor_supervisor_step(&s, true, false, 0));
    EXPECT_FALSE(motor_supervisor_step(&s, true, false, MOTOR_FAULT_OVERCURRENT));
    EXPECT_EQ(s.latched, MOTOR_FAULT_OVERCURRENT);
    EXPECT_FALSE(motor_supervisor_step(&s, true, false, 0));                  // fault gone, still latched
    EXPECT_FALSE(motor_supervisor_step(&s, true, true, MOTOR_FAULT_BATTERY)); // clear refused
    EXPECT_EQ(s.latched, MOTOR_FAULT_OVERCURRENT | MOTOR_FAULT_BATTERY);
    EXPECT_FALSE(motor_supervisor_step(&s, true, true, 0)); // cleared -> DISABLED
    EXPECT_EQ(s.state, MOTOR_SUP_DISABLED);
    EXPECT_EQ(s.latched, 0u);
    EXPECT_TRUE(motor_supervisor_step(&s, true, false, 0));
}

namespace {
struct Channel {
    motor_channel_t ch{};
    motor_channel_command_t cmd{};
    explicit Channel(bool dribbler = false)
    {
        motor_channel_config_t cfg;
        if (dribbler)
            motor_channel_default_dribbler(&cfg);
        else
            motor_channel_default_wheel(&cfg);
        EXPECT_TRUE(motor_channel_init(&ch, &cfg));
        cmd.mode = MOTOR_MODE_DUTY;
        cmd.enable = true;
        cmd.duty_q15 = 16384;
    }
    static motor_channel_input_t good()
    {
        motor_channel_input_t in{};
        in.hall = 5;
        in.current_adc = 2048;
        in.battery_mv = 14800;
        in.time_us = 1000;
        return in;
    }
    motor_channel_output_t step(const motor_channel_input_t &in)
    {
        return motor_channel_step(&ch, &in, &cmd);
    }
};
} // namespace

TEST(MotorChannel, DirectDutyModeDrivesHalfDutyAs750ClocksForwardAndNegativeDutyInReverse)
{
    Channel c;
    motor_channel_input_t in = Channel::good();
    motor_channel_output_t o = c.step(in);
    EXPECT_EQ(o.drive, MOTOR_DRIVE_FORWARD);
    EXPECT_EQ(o.duty_clocks, 750u);
    EXPECT_EQ(o.faults, 0u);
    c.cmd.duty_q15 = -32767;
    o = c.step(in);
    EXPECT_EQ(o.drive, MOTOR_DRIVE_REVERSE);
    EXPECT_EQ(o.duty_clocks, 1500u);
    c.cmd.enable = false;
    o = c.step(in);
    EXPECT_EQ(o.drive, MOTOR_DRIVE_OFF);
    EXPECT_EQ(o.duty_clocks, 0u);
    c.cmd.enable = true;
    c.cmd.mode = MOTOR_MODE_OFF;
    EXPECT_EQ(c.step(in).drive, MOTOR_DRIVE_OFF);
}

TEST(MotorChannel, EveryFaultSourceForcesSafeOffWithinOneTickAndLatches)
{
    struct Case {
        const char *name;
        uint16_t bit;
        void (*spoil)(motor_channel_input_t &);
    };
    const Case cases[] = {
        {"hall 000", MOTOR_FAULT_HALL_INVALID, [](motor_channel_input_t &in) { in.hall = 0; }},
        {"hall 111", MOTOR_FAULT_HALL_INVALID, [](motor_channel_input_t &in) { in.hall = 7; }},
        {"hall flag", MOTOR_FAULT_HALL_INVALID, [](motor_channel_input_t &in) { in.invalid_hall = true; }},
        {"hall out of range", MOTOR_FAULT_INPUT, [](motor_channel_input_t &in) { in.hall = 9; }},
        {"adc out of range", MOTOR_FAULT_INPUT, [](motor_channel_input_t &in) { in.current_adc = 5000; }},
        {"battery low", MOTOR_FAULT_BATTERY, [](motor_channel_input_t &in) { in.battery_mv = 9000; }},
        {"battery high", MOTOR_FAULT_BATTERY, [](motor_channel_input_t &in) { in.battery_mv = 19000; }},
        {"skipped hall steps", MOTOR_FAULT_HALL_SEQUENCE,
         [](motor_channel_input_t &in) { in.hall_bad_transitions = 5; }},
        {"encoder errors", MOTOR_FAULT_ENCODER, [](motor_channel_input_t &in) { in.encoder_errors = 5; }},
    };
    for (const Case &k : cases) {
        Channel c;
        motor_channel_input_t in = Channel::good();
        ASSERT_EQ(c.step(in).drive, MOTOR_DRIVE_FORWARD) << k.name;
        k.spoil(in);
        in.time_us += 1667;
        motor_channel_output_t o = c.step(in);
        EXPECT_EQ(o.drive, MOTOR_DRIVE_OFF) << k.name;
        EXPECT_EQ(o.duty_clocks, 0u) << k.name;
        EXPECT_TRUE(o.faults & k.bit) << k.name;
        EXPECT_EQ(o.state, MOTOR_SUP_FAULT) << k.name;
        // The fault stays latched after the cause went away ...
        motor_channel_input_t ok = Channel::good();
        ok.hall_bad_transitions = in.hall_bad_transitions;
        ok.encoder_errors = in.encoder_errors;
        o = c.step(ok);
        EXPECT_EQ(o.drive, MOTOR_DRIVE_OFF) << k.name;
        EXPECT_TRUE(o.faults & k.bit) << k.name;
        // ... until cleared: the clear tick ends in DISABLED (still off), the next
        // enabled tick drives again.
        c.cmd.clear_faults = true;
        o = c.step(ok);
        EXPECT_TRUE(o.clear_hall_fault);
        EXPECT_EQ(o.faults, 0u) << k.name;
        EXPECT_EQ(o.state, MOTOR_SUP_DISABLED) << k.name;
        EXPECT_EQ(o.drive, MOTOR_DRIVE_OFF) << k.name;
        c.cmd.clear_faults = false;
        o = c.step(ok);
        EXPECT_EQ(o.drive, MOTOR_DRIVE_FORWARD) << k.name;
    }
}

TEST(MotorChannel, TheHalsLatchedInvalidHallFlagClearsThroughTheOutputFlagInTwoTicks)
{
    Channel c;
    motor_channel_input_t in = Channel::good();
    in.invalid_hall = true; // the HAL latched a 000/111 earlier; the hall is fine now
    EXPECT_EQ(c.step(in).state, MOTOR_SUP_FAULT);
    c.cmd.clear_faults = true;
    motor_channel_output_t o = c.step(in);
    EXPECT_EQ(o.state, MOTOR_SUP_FAULT); // the flag is still set in this tick's input
    ASSERT_TRUE(o.clear_hall_fault);
    in.invalid_hall = false; // the robot loop called hal_hall_clear_fault()
    o = c.step(in);
    EXPECT_EQ(o.state, MOTOR_SUP_DISABLED);
    c.cmd.clear_faults = false;
    EXPECT_EQ(c.step(in).drive, MOTOR_DRIVE_FORWARD);
}

TEST(MotorChannel, OneSkippedHallStepIsToleratedButFiveWithin80msFault)
{
    Channel c;
    motor_channel_input_t in = Channel::good();
    c.step(in);
    for (int k = 0; k < 200; ++k) {
        if (k % 40 == 0)
            ++in.hall_bad_transitions; // one every 67 ms
        EXPECT_EQ(c.step(in).faults, 0u) << k;
    }
    for (int k = 0; k < 5; ++k) {
        in.hall_bad_transitions++;
        c.step(in);
        c.step(in);
        c.step(in);
    }
    EXPECT_TRUE(c.step(in).faults & MOTOR_FAULT_HALL_SEQUENCE);
}

TEST(MotorChannel, DisconnectedEncoderOnASpinningWheelFaultsWithin100ms)
{
    motor_channel_config_t cfg;
    motor_channel_default_wheel(&cfg);
    motor_channel_t ch;
    ASSERT_TRUE(motor_channel_init(&ch, &cfg));
    MotorPlant plant(wheel_data());
    motor_channel_command_t cmd{};
    cmd.mode = MOTOR_MODE_SPEED;
    cmd.enable = true;
    cmd.speed_rad_s_q16 = 100 * 65536;
    motor_channel_output_t o{};
    for (int k = 0; k < 300; ++k) {
        const motor_channel_input_t in = plant.sensors();
        o = motor_channel_step(&ch, &in, &cmd);
        plant.tick(o.drive, o.duty_clocks);
    }
    ASSERT_EQ(o.faults, 0u);
    int fault_tick = -1;
    for (int k = 0; k < 120 && fault_tick < 0; ++k) {
        motor_channel_input_t in = plant.sensors();
        in.encoder_count = 1234; // stuck
        o = motor_channel_step(&ch, &in, &cmd);
        plant.tick(o.drive, o.duty_clocks);
        if (o.faults & MOTOR_FAULT_HALL_ENCODER)
            fault_tick = k;
    }
    EXPECT_GE(fault_tick, 0);
    EXPECT_LT(fault_tick, 60);
    EXPECT_EQ(o.drive, MOTOR_DRIVE_OFF);
}

TEST(MotorChannel, ARejectedConfigKeepsTheMotorOffWithTheConfigFault)
{
    motor_channel_config_t cfg;
    motor_channel_default_wheel(&cfg);
    cfg.motor.resistance_mohm = 0;
    motor_channel_t ch;
    EXPECT_FALSE(motor_channel_init(&ch, &cfg));
    motor_channel_command_t cmd{};
    cmd.mode = MOTOR_MODE_DUTY;
    cmd.enable = true;
    cmd.duty_q15 = 10000;
    cmd.clear_faults = true;
    const motor_channel_input_t in = Channel::good();
    for (int k = 0; k < 5; ++k) {
        const motor_channel_output_t o = motor_channel_step(&ch, &in, &cmd);
        EXPECT_EQ(o.drive, MOTOR_DRIVE_OFF);
        EXPECT_TRUE(o.faults & MOTOR_FAULT_CONFIG);
    }
    EXPECT_FALSE(motor_channel_init(&ch, nullptr));
}

TEST(MotorChannel, MissingInputOrCommandIsAnInputFaultAndSafeOff)
{
    Channel c;
    const motor_channel_input_t in = Channel::good();
    ASSERT_EQ(c.step(in).drive, MOTOR_DRIVE_FORWARD);
    motor_channel_output_t o = motor_channel_step(&c.ch, nullptr, &c.cmd);
    EXPECT_EQ(o.drive, MOTOR_DRIVE_OFF);
    EXPECT_TRUE(o.faults & MOTOR_FAULT_INPUT);
    o = motor_channel_step(&c.ch, &in, nullptr);
    EXPECT_EQ(o.drive, MOTOR_DRIVE_OFF);
}

TEST(MotorChannel, WheelSpeedFrom10CountsPerTickIs26_18RadPerSecondAfterTheFilter)
{
    Channel c;
    motor_channel_input_t in = Channel::good();
    motor_channel_output_t o{};
    for (int k = 0; k < 10; ++k) {
        in.encoder_count = static_cast<uint16_t>(65500 + 10 * k); // wraps
        o = c.step(in);
    }
    EXPECT_NEAR(q16_to_d(o.speed_rad_s_q16), 26.18, 0.01);
    EXPECT_NEAR(q16_to_d(o.raw_speed_rad_s_q16), 26.18, 0.01);
}
