// The simulator side of the HAL behaves like the FPGA: sensors change only when latched,
// the watchdog forces the gates off, byte queues are bounded FIFOs.
#include <gtest/gtest.h>

#include <vector>

extern "C" {
#include "hal_sim.h"
}

namespace {

skuba_hal_t powered(uint32_t t0_us = 0u)
{
    skuba_hal_t hal;
    hal_sim_init(&hal, hal_identity_t{3, 1}, t0_us, 5000u);
    return hal;
}

TEST(HalSim, SensorsChangeOnlyWhenLatched)
{
    skuba_hal_t hal = powered();
    hal.live.encoder[0].count = 1440u;
    hal.live.adc[HAL_ADC_BATTERY] = 2960u;
    hal_encoder_t e;
    hal_encoder_read(&hal, 0, &e);
    EXPECT_EQ(e.count, 0u);
    hal_inputs_latch(&hal);
    hal_encoder_read(&hal, 0, &e);
    EXPECT_EQ(e.count, 1440u);
    EXPECT_EQ(hal_adc_read(&hal, HAL_ADC_BATTERY), 2960u);
}

TEST(HalSim, WatchdogForcesGatesOffFiveMillisecondsAfterTheLastKick)
{
    skuba_hal_t hal = powered(0xFFFFF000u); // the counter wraps during the test
    hal_motor_write(&hal, 0, HAL_DRIVE_FORWARD, 750u);
    hal_sim_tick(&hal);                              // committed at the period's start
    for (uint32_t t = 0; t <= 100000u; t += 1667u) { // kicked every tick: stays on
        hal_sim_set_time(&hal, 0xFFFFF000u + t);
        hal_watchdog_kick(&hal);
    }
    EXPECT_EQ(hal_sim_drive(&hal, 0), HAL_DRIVE_FORWARD);
    const uint32_t last_kick = hal.time_us;
    EXPECT_EQ(hal_sim_watchdog_deadline_us(&hal), last_kick + 5000u);
    hal_sim_set_time(&hal, last_kick + 4999u);
    EXPECT_FALSE(hal_sim_gates_forced_off(&hal));
    hal_sim_set_time(&hal, last_kick + 5000u); // at the stated time, not after it
    EXPECT_TRUE(hal_sim_gates_forced_off(&hal));
    EXPECT_EQ(hal_sim_drive(&hal, 0), HAL_DRIVE_OFF);
    hal_watchdog_kick(&hal); // too late: latched until power-up
    EXPECT_TRUE(hal_watchdog_expired(&hal));
}

TEST(HalSim, TickOverrunsAreCounted)
{
    skuba_hal_t hal = powered();
    hal_sim_tick(&hal);
    hal_sim_tick(&hal); // the firmware missed one period
    EXPECT_TRUE(hal_tick_take(&hal));
    EXPECT_FALSE(hal_tick_take(&hal));
    EXPECT_EQ(hal_tick_overruns(&hal), 1u);
}

TEST(HalSim, QueuesAreBoundedFifos)
{
    skuba_hal_t hal = powered();
    std::vector<uint8_t> bytes(HAL_SIM_QUEUE_BYTES + 10);
    for (size_t i = 0; i < bytes.size(); ++i) {
        bytes[i] = static_cast<uint8_t>(i);
    }
    EXPECT_EQ(hal_sim_queue_push(&hal.radio_rx, bytes.data(), bytes.size()), HAL_SIM_QUEUE_BYTES);
    EXPECT_EQ(hal.radio_rx.overruns, 10u);
    std::vector<uint8_t> got(HAL_SIM_QUEUE_BYTES);
    EXPECT_EQ(hal_radio_read(&hal, got.data(), 100), 100u);
    EXPECT_EQ(got[99], 99u);
    EXPECT_EQ(hal_sim_queue_push(&hal.radio_rx, bytes.data(), 50), 50u); // wraps inside
    EXPECT_EQ(hal_radio_read(&hal, got.data(), got.size()), HAL_SIM_QUEUE_BYTES - 100 + 50);
    EXPECT_EQ(got[0], 100u);
    EXPECT_EQ(got[HAL_SIM_QUEUE_BYTES - 100], 0u);
}

TEST(HalSim, MotorWriteClampsAndRejectsUnknownModes)
{
    skuba_hal_t hal = powered();
    hal_motor_write(&hal, HAL_MOTOR_DRIBBLER, HAL_DRIVE_REVERSE, 9999u);
    hal_motor_write(&hal, 1, static_cast<hal_drive_t>(7), 10u);
    hal_sim_tick(&hal);
    EXPECT_EQ(hal.out.duty_clocks[HAL_MOTOR_DRIBBLER], HAL_PWM_PERIOD_CLOCKS);
    EXPECT_EQ(hal_sim_drive(&hal, 1), HAL_DRIVE_OFF);
    EXPECT_EQ(hal.out.duty_clocks[1], 0u);
}

TEST(HalSim, MotorOutputsWrittenInTickNActAtTheStartOfTickNPlusOneOnly)
{
    skuba_hal_t hal = powered();
    hal_sim_tick(&hal); // period n begins
    ASSERT_TRUE(hal_tick_take(&hal));
    hal_motor_write(&hal, 0, HAL_DRIVE_FORWARD, 750u);
    // Late in period n, whenever the firmware finished: the power stage still applies
    // what was committed at the start of n.
    hal_sim_set_time(&hal, hal.time_us + 1500u);
    EXPECT_EQ(hal_sim_drive(&hal, 0), HAL_DRIVE_OFF);
    EXPECT_EQ(hal.out.duty_clocks[0], 0u);
    hal_sim_tick(&hal); // period n + 1: committed
    EXPECT_EQ(hal_sim_drive(&hal, 0), HAL_DRIVE_FORWARD);
    EXPECT_EQ(hal.out.duty_clocks[0], 750u);
    // A write in n + 1 leaves n + 1's output alone until n + 2.
    hal_motor_write(&hal, 0, HAL_DRIVE_REVERSE, 100u);
    EXPECT_EQ(hal_sim_drive(&hal, 0), HAL_DRIVE_FORWARD);
    hal_sim_tick(&hal);
    EXPECT_EQ(hal_sim_drive(&hal, 0), HAL_DRIVE_REVERSE);
    EXPECT_EQ(hal.out.duty_clocks[0], 100u);
}

TEST(HalSim, RadioAndKickerBytesDroppedByAFullQueueAreCounted)
{
    skuba_hal_t hal = powered();
    std::vector<uint8_t> bytes(HAL_SIM_QUEUE_BYTES + 7);
    hal_sim_queue_push(&hal.radio_rx, bytes.data(), bytes.size());
    hal_sim_queue_push(&hal.kicker_rx, bytes.data(), HAL_SIM_QUEUE_BYTES + 3);
    EXPECT_EQ(hal_radio_rx_dropped(&hal), 7u);
    EXPECT_EQ(hal_kicker_rx_dropped(&hal), 3u);
}

} // namespace
