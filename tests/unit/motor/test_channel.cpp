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

// Each cause faults once it persists: one tick, except the battery range (30 ticks, 50 ms).
TEST(MotorChannel, EveryFaultSourceForcesSafeOffOnceItPersistsAndLatches)
{
    struct Case {
        const char *name;
        uint16_t bit;
        void (*spoil)(motor_channel_input_t &);
        int ticks = 1;
    };
    const Case cases[] = {
        {"hall 000", MOTOR_FAULT_HALL_INVALID, [](motor_channel_input_t &in) { in.hall = 0; }},
        {"hall 111", MOTOR_FAULT_HALL_INVALID, [](motor_channel_input_t &in) { in.hall = 7; }},
        {"hall flag", MOTOR_FAULT_HALL_INVALID, [](motor_channel_input_t &in) { in.invalid_hall = true; }},
        {"hall out of range", MOTOR_FAULT_INPUT, [](motor_channel_input_t &in) { in.hall = 9; }},
        {"adc out of range", MOTOR_FAULT_INPUT, [](motor_channel_input_t &in) { in.current_adc = 5000; }},
        {"battery low", MOTOR_FAULT_BATTERY, [](motor_channel_input_t &in) { in.battery_mv = 9000; }, 30},
        {"battery high", MOTOR_FAULT_BATTERY, [](motor_channel_input_t &in) { in.battery_mv = 19000; }, 30},
        {"skipped hall steps", MOTOR_FAULT_HALL_SEQUENCE,
         [](motor_channel_input_t &in) { in.hall_bad_transitions = 5; }},
        {"encoder errors", MOTOR_FAULT_ENCODER, [](motor_channel_input_t &in) { in.encoder_errors = 5; }},
    };
    for (const Case &k : cases) {
        Channel c;
        motor_channel_input_t in = Channel::good();
        ASSERT_EQ(c.step(in).drive, MOTOR_DRIVE_FORWARD) << k.name;
        k.spoil(in);
        for (int t = 1; t < k.ticks; ++t) {
            in.time_us += 1667;
            ASSERT_EQ(c.step(in).drive, MOTOR_DRIVE_FORWARD) << k.name << " tick " << t;
        }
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

TEST(MotorChannel, OneBatterySampleAt9_9VDoesNotFaultButA50msSagBelow10VDoes)
{
    Channel c;
    motor_channel_input_t in = Channel::good();
    ASSERT_EQ(c.step(in).drive, MOTOR_DRIVE_FORWARD);
    // One 1.67 ms sample at 9.9 V (a load step), then back to 14.8 V: no fault, ever.
    in.battery_mv = 9900;
    EXPECT_EQ(c.step(in).faults, 0u);
    in.battery_mv = 14800;
    for (int k = 0; k < 600; ++k) {
        const motor_channel_output_t o = c.step(in);
        ASSERT_EQ(o.faults, 0u) << k;
        ASSERT_EQ(o.drive, MOTOR_DRIVE_FORWARD) << k;
    }
    // 29 ticks (48 ms) below 10 V are tolerated, the 30th (50 ms) faults.
    in.battery_mv = 9900;
    for (int k = 1; k < 30; ++k) {
        ASSERT_EQ(c.step(in).faults, 0u) << k;
    }
    EXPECT_TRUE(c.step(in).faults & MOTOR_FAULT_BATTERY);
}

namespace {
// Current sensor reading for a current in mA (5 mA per count around 2048).
uint16_t adc_for_ma(int ma) { return static_cast<uint16_t>(2048 + ma / 5); }
} // namespace

TEST(MotorChannel, I2tTripsAfter1_6sAt10_24AButNeverAt3AOr2A)
{
    // 150 A^2*s over 3 A continuous: (10.24^2 - 9) A^2 for 1.57 s.
    Channel c;
    motor_channel_input_t in = Channel::good();
    in.current_adc = 4095; // full scale, 10.235 A
    int fault_tick = -1;
    for (int k = 0; k < 1200 && fault_tick < 0; ++k) {
        if (c.step(in).faults & MOTOR_FAULT_I2T) {
            fault_tick = k;
        }
    }
    EXPECT_GE(fault_tick, 900);  // not before 1.5 s
    EXPECT_LE(fault_tick, 1000); // by 1.67 s
    for (int ma : {3000, 2000}) {
        Channel d;
        in.current_adc = adc_for_ma(ma);
        for (int k = 0; k < 60 * 600; ++k) {
            ASSERT_EQ(d.step(in).faults, 0u) << ma << " mA, tick " << k;
        }
    }
}

TEST(MotorChannel, I2tCoolsDown7APulsesOf1sEvery6sNeverTrip)
{
    Channel c;
    motor_channel_input_t in = Channel::good();
    for (int cycle = 0; cycle < 30; ++cycle) {
        in.current_adc = adc_for_ma(7000);
        for (int k = 0; k < 600; ++k) {
            ASSERT_EQ(c.step(in).faults, 0u) << cycle;
        }
        in.current_adc = adc_for_ma(0);
        for (int k = 0; k < 3000; ++k) {
            ASSERT_EQ(c.step(in).faults, 0u) << cycle;
        }
    }
}

TEST(MotorChannel, ABlockedWheelAskedFor100RadPerSecondFaultsAsStalledAfter0_5s)
{
    motor_channel_config_t cfg;
    motor_channel_default_wheel(&cfg);
    motor_channel_t ch;
    ASSERT_TRUE(motor_channel_init(&ch, &cfg));
    MotorPlant plant(wheel_data());
    plant.load_nm = 1.0; // far above the 0.31 N*m stall torque: the shaft cannot turn
    motor_channel_command_t cmd{};
    cmd.mode = MOTOR_MODE_SPEED;
    cmd.enable = true;
    cmd.speed_rad_s_q16 = 100 * 65536;
    int fault_tick = -1;
    for (int k = 0; k < 600 && fault_tick < 0; ++k) {
        motor_channel_input_t in = plant.sensors();
        const motor_channel_output_t o = motor_channel_step(&ch, &in, &cmd);
        plant.tick(o.drive, o.duty_clocks);
        if (o.faults != 0u) {
            EXPECT_EQ(o.faults, MOTOR_FAULT_STALL);
            fault_tick = k;
        }
    }
    EXPECT_GE(fault_tick, 295); // 0.5 s of saturated duty, not sooner
    EXPECT_LE(fault_tick, 320);
}

TEST(MotorChannel, AFreeWheelAcceleratingFromRestTo300RadPerSecondNeverStalls)
{
    motor_channel_config_t cfg;
    motor_channel_default_wheel(&cfg);
    motor_channel_t ch;
    ASSERT_TRUE(motor_channel_init(&ch, &cfg));
    MotorPlant plant(wheel_data());
    motor_channel_command_t cmd{};
    cmd.mode = MOTOR_MODE_SPEED;
    cmd.enable = true;
    for (int sp : {300, -300, 0, 50, -50}) {
        cmd.speed_rad_s_q16 = sp * 65536;
        for (int k = 0; k < 1200; ++k) {
            motor_channel_input_t in = plant.sensors();
            const motor_channel_output_t o = motor_channel_step(&ch, &in, &cmd);
            plant.tick(o.drive, o.duty_clocks);
            ASSERT_EQ(o.faults, 0u) << sp << " rad/s, tick " << k;
        }
    }
}
