/*
 * Kicker board firmware entry on its soft core.
 *
 * Each 1 kHz tick: take the link bytes, read the capacitor ADC, breakbeam and pulse
 * timer, step the kicker state machine (kicker/kicker.h), drive charger and coils, send
 * a status frame, kick the watchdog. All state lives in main()'s frame (no mutable
 * globals). Memory budget: kicker_board.ld and docs/kicker.md.
 */
#include <stddef.h>
#include <stdint.h>

#include "kicker/kicker.h"
#include "kicker_fpga_regs.h"
#include "kicker_hal_target.h"

/* Watchdog: 5 ms without a kick (five missed ticks) forces charger and coils off. */
#define WATCHDOG_TIMEOUT_US 5000u
/* Status at least this often, also while no command arrives. */
#define STATUS_PERIOD_US 10000u

int main(void)
{
    skuba_kicker_hal_t hal;
    if (kicker_hal_target_init(&hal, KFPGA_BASE, KICKER_HAL_CLOCK_HZ / KLINK_BAUD, WATCHDOG_TIMEOUT_US) !=
        KICKER_HAL_TARGET_OK) {
        return 1; /* wrong bitstream: park; the watchdog keeps charger and coils off */
    }
    kicker_config_t config;
    kicker_config_default(&config);
    config.cap_mv_per_count = KICKER_HAL_CAP_MV_PER_COUNT;
    kicker_t kicker;
    uint32_t last_status_us = kicker_hal_time_us(&hal);
    (void)kicker_init(&kicker, &config, last_status_us);
    const bool watchdog_reset = kicker_hal_reset_by_watchdog(&hal);

    for (;;) {
        if (!kicker_hal_tick_take(&hal)) {
            continue;
        }
        const uint32_t now = kicker_hal_time_us(&hal);
        const uint32_t accepted_before = kicker.link.parser.accepted;
        uint8_t rx[16];
        size_t n;
        unsigned reads = 0;
        while (reads++ < 8u && (n = kicker_hal_link_read(&hal, rx, sizeof rx)) > 0u) {
            kicker_feed_link(&kicker, rx, n, now);
        }

        kicker_hal_cap_t cap;
        kicker_hal_cap_read(&hal, &cap);
        kicker_inputs_t in = {
            .now_us = now,
            .cap_counts = cap.counts,
            .cap_seq = cap.seq,
            .breakbeam_raw = kicker_hal_breakbeam(&hal),
            .pulse_busy = kicker_hal_pulse_busy(&hal),
            .watchdog_reset = watchdog_reset,
        };
        kicker_outputs_t out;
        kicker_step(&kicker, &in, &out);
        kicker_hal_charger_enable(&hal, out.charger_enable);
        if (out.pulse_start) {
            (void)kicker_hal_pulse_start(
                &hal, out.pulse_coil == KICKER_COIL_CHIP ? KICKER_HAL_COIL_CHIP : KICKER_HAL_COIL_KICK,
                out.pulse_us);
        }

        if (kicker.link.parser.accepted != accepted_before ||
            time_elapsed_us(now, last_status_us) >= STATUS_PERIOD_US) {
            uint8_t tx[KLINK_STATUS_BYTES];
            if (kicker_status_frame(&kicker, tx) == KLINK_STATUS_BYTES) {
                (void)kicker_hal_link_write(&hal, tx, sizeof tx);
            }
            last_status_us = now;
        }
        kicker_hal_watchdog_kick(&hal);
    }
}
