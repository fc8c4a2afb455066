// The kicker board's HAL, sim side, and a whole kicker board (firmware/kicker over the
// sim HAL) talking to the main-board driver through byte queues: charge, kick with the
// ball, lose the link and discharge.
#include <gtest/gtest.h>

#include <vector>

extern "C" {
#include "kicker/kicker.h"
#include "kicker/link.h"
#include "kicker_hal_sim.h"
}

namespace {

TEST(KickerHalSim, PulseEndsByItselfAndGatesTheChargerOffMeanwhile)
{
    skuba_kicker_hal_t hal;
    kicker_hal_sim_init(&hal, 0xFFFFFF00u, 0);
    kicker_hal_charger_enable(&hal, true);
    EXPECT_TRUE(kicker_hal_sim_charger_on(&hal));
    ASSERT_TRUE(kicker_hal_pulse_start(&hal, KICKER_HAL_COIL_KICK, 3000));
    EXPECT_FALSE(kicker_hal_sim_charger_on(&hal));
    EXPECT_TRUE(kicker_hal_sim_coil_on(&hal, KICKER_HAL_COIL_KICK));
    EXPECT_FALSE(kicker_hal_pulse_start(&hal, KICKER_HAL_COIL_CHIP, 1000)); // busy
    kicker_hal_sim_set_time(&hal, 0xFFFFFF00u + 2999u);
    EXPECT_TRUE(kicker_hal_pulse_busy(&hal));
    kicker_hal_sim_set_time(&hal, 0xFFFFFF00u + 3000u);
    EXPECT_FALSE(kicker_hal_pulse_busy(&hal));
    EXPECT_TRUE(kicker_hal_sim_charger_on(&hal));
    EXPECT_FALSE(kicker_hal_pulse_start(&hal, KICKER_HAL_COIL_KICK, 10001)); // above the hardware cap
}

TEST(KickerHalSim, LinkBytesDroppedByAFullReceiveQueueAreCounted)
{
    skuba_kicker_hal_t hal;
    kicker_hal_sim_init(&hal, 0, 0);
    std::vector<uint8_t> bytes(HAL_SIM_QUEUE_BYTES + 9);
    hal_sim_queue_push(&hal.link_rx, bytes.data(), bytes.size());
    EXPECT_EQ(kicker_hal_link_rx_dropped(&hal), 9u);
}

TEST(KickerHalSim, WatchdogForcesChargerAndCoilsOff5MillisecondsAfterTheLastKick)
{
    skuba_kicker_hal_t hal;
    kicker_hal_sim_init(&hal, 0, 5000);
    kicker_hal_charger_enable(&hal, true);
    ASSERT_TRUE(kicker_hal_pulse_start(&hal, KICKER_HAL_COIL_CHIP, 8000));
    kicker_hal_sim_set_time(&hal, 5001);
    EXPECT_TRUE(kicker_hal_watchdog_expired(&hal));
    EXPECT_FALSE(kicker_hal_sim_charger_on(&hal));
    EXPECT_FALSE(kicker_hal_sim_coil_on(&hal, KICKER_HAL_COIL_CHIP));
    EXPECT_FALSE(kicker_hal_pulse_start(&hal, KICKER_HAL_COIL_KICK, 100));
}

// Both boards, stepped at 1 kHz (kicker) and 600 Hz (main board) on one microsecond clock.
struct Robot {
    skuba_kicker_hal_t hal;
    kicker_t kicker;
    kicker_driver_t driver;
    kicker_request_t req{};
    double cap_v = 0;
    bool link_cut = false;
    uint32_t t = 0;
    uint32_t next_main = 0;
    uint32_t next_kick = 0;

    Robot()
    {
        kicker_hal_sim_init(&hal, 0, KICKER_HAL_WATCHDOG_DEFAULT_US);
        kicker_config_t c;
        kicker_config_default(&c);
        EXPECT_TRUE(kicker_init(&kicker, &c, 0));
        kicker_driver_config_t dc{0};
        kicker_driver_init(&driver, &dc);
        req.charge_enable = true;
        req.target_v = 220;
    }
    void kicker_tick()
    {
        uint8_t buf[64];
        size_t n;
        while ((n = kicker_hal_link_read(&hal, buf, sizeof buf)) > 0) {
            kicker_feed_link(&kicker, buf, n, t);
        }
        kicker_hal_cap_t cap;
        kicker_hal_cap_read(&hal, &cap);
        kicker_inputs_t in{t,    cap.counts, cap.seq, kicker_hal_breakbeam(&hal), kicker_hal_pulse_busy(&hal),
                           false};
        kicker_outputs_t out;
        kicker_step(&kicker, &in, &out);
        kicker_hal_charger_enable(&hal, out.charger_enable);
        if (out.pulse_start) {
            kicker_hal_pulse_start(&hal, static_cast<kicker_hal_coil_t>(out.pulse_coil), out.pulse_us);
        }
        uint8_t tx[KLINK_STATUS_BYTES];
        ASSERT_EQ(kicker_status_frame(&kicker, tx), KLINK_STATUS_BYTES);
        kicker_hal_link_write(&hal, tx, sizeof tx);
        kicker_hal_watchdog_kick(&hal);
    }
    void main_tick()
    {
        uint8_t rx[64];
        const size_t n = hal_sim_queue_pop(&hal.link_tx, rx, sizeof rx);
        uint8_t tx[KLINK_COMMAND_BYTES];
        const size_t m = kicker_driver_step(&driver, t, rx, n, &req, tx);
        req.new_kick = false;
        if (!link_cut) {
            hal_sim_queue_push(&hal.link_rx, tx, m);
        }
    }
    void run_ms(uint32_t ms)
    {
        const uint32_t end = t + ms * 1000u;
        while (static_cast<int32_t>(t - end) < 0) {
            t += 100u;
            kicker_hal_sim_set_time(&hal, t);
            // Plant: 2 kV/s charger, a pulse drains 4 V per ms, conversions every 100 us.
            if (kicker_hal_sim_charger_on(&hal)) {
                cap_v += 0.2;
            }
            if (kicker_hal_sim_coil_on(&hal, KICKER_HAL_COIL_KICK) ||
                kicker_hal_sim_coil_on(&hal, KICKER_HAL_COIL_CHIP)) {
                cap_v = cap_v > 0.4 ? cap_v - 0.4 : 0;
            }
            hal.cap_counts = static_cast<uint16_t>(cap_v * 1000.0 / KICKER_HAL_CAP_MV_PER_COUNT);
            ++hal.cap_seq;
            if (static_cast<int32_t>(t - next_kick) >= 0) {
                next_kick += 1000u;
                kicker_tick();
            }
            if (static_cast<int32_t>(t - next_main) >= 0) {
                next_main += 1667u;
                main_tick();
            }
        }
    }
};

TEST(KickerBoard, ChargesTo220VoltsKicksOnceWithTheBallAndDischargesAfterLinkLoss)
{
    Robot r;
    r.run_ms(300);
    EXPECT_TRUE(kicker_driver_link_ok(&r.driver, r.t));
    EXPECT_EQ(r.driver.status.state, KICKER_STATE_READY);
    EXPECT_NEAR(r.driver.status.cap_dv / 10.0, 220.0, 3.0);
    // The kicker acknowledges one of the latest two commands (one may still be in flight).
    EXPECT_LE(static_cast<uint8_t>(r.driver.sequence - r.driver.status.ack_sequence), 2u);

    r.req.action = KLINK_ACTION_KICK;
    r.req.on_breakbeam = true;
    r.req.pulse_us = 5000;
    r.req.new_kick = true;
    r.run_ms(50);
    EXPECT_EQ(r.hal.pulses[KICKER_HAL_COIL_KICK], 0u); // armed, no ball yet
    EXPECT_TRUE(r.driver.status.flags & KLINK_STATUS_ARMED);
    r.hal.breakbeam_blocked = true;
    r.run_ms(50);
    EXPECT_EQ(r.hal.pulses[KICKER_HAL_COIL_KICK], 1u);
    EXPECT_EQ(r.driver.status.last_kick_id, r.driver.kick_id);
    r.run_ms(300);
    EXPECT_EQ(r.hal.pulses[KICKER_HAL_COIL_KICK], 1u); // once per kick id
    EXPECT_EQ(r.driver.status.state, KICKER_STATE_READY);

    r.link_cut = true; // main -> kicker cable cut: the kicker discharges
    r.run_ms(60);
    EXPECT_EQ(r.kicker.state, KICKER_STATE_DISCHARGING);
    r.run_ms(3000);
    EXPECT_LE(r.cap_v, 30.0);
    EXPECT_EQ(r.kicker.state, KICKER_STATE_SAFE);
    EXPECT_TRUE(r.driver.status.faults & KICKER_FAULT_LINK_LOST);
    EXPECT_FALSE(r.hal.watchdog_expired);
}

} // namespace
