#include "app/kicker_app.h"

bool kicker_app_init(kicker_app_t *app, const kicker_config_t *config, const skuba_kicker_hal_t *hal)
{
    app->last_status_us = kicker_hal_time_us(hal);
    app->watchdog_reset = kicker_hal_reset_by_watchdog(hal);
    return kicker_init(&app->kicker, config, app->last_status_us);
}

bool kicker_app_tick(skuba_kicker_hal_t *hal, kicker_app_t *app)
{
    if (!kicker_hal_tick_take(hal)) {
        return false;
    }
    kicker_t *k = &app->kicker;
    const uint32_t now = kicker_hal_time_us(hal);
    const uint32_t accepted_before = k->link.parser.accepted;
    uint8_t rx[16];
    size_t n;
    unsigned reads = 0;
    while (reads++ < 8u && (n = kicker_hal_link_read(hal, rx, sizeof rx)) > 0u) {
        kicker_feed_link(k, rx, n, now);
    }

    kicker_hal_cap_t cap;
    kicker_hal_cap_read(hal, &cap);
    const kicker_inputs_t in = {
        .now_us = now,
        .cap_counts = cap.counts,
        .cap_seq = cap.seq,
        .breakbeam_raw = kicker_hal_breakbeam(hal),
        .pulse_busy = kicker_hal_pulse_busy(hal),
        .watchdog_reset = app->watchdog_reset,
    };
    kicker_outputs_t out;
    kicker_step(k, &in, &out);
    kicker_hal_charger_enable(hal, out.charger_enable);
    if (out.pulse_start) {
        const bool started = kicker_hal_pulse_start(
            hal, out.pulse_coil == KICKER_COIL_CHIP ? KICKER_HAL_COIL_CHIP : KICKER_HAL_COIL_KICK,
            out.pulse_us);
        kicker_pulse_result(k, &out, started);
    }
    app->link_rx_dropped = kicker_hal_link_rx_dropped(hal); /* bytes the UART lost (wrapping) */

    if (k->link.parser.accepted != accepted_before ||
        time_elapsed_us(now, app->last_status_us) >= KICKER_APP_STATUS_PERIOD_US) {
        uint8_t tx[KLINK_STATUS_BYTES];
        if (kicker_status_frame(k, tx) == KLINK_STATUS_BYTES) {
            (void)kicker_hal_link_write(hal, tx, sizeof tx);
        }
        app->last_status_us = now;
    }
    kicker_hal_watchdog_kick(hal);
    return true;
}
