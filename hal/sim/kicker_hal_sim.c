#include "kicker_hal_sim.h"

#include <string.h>

#include "common/fixed.h"

void kicker_hal_sim_init(skuba_kicker_hal_t *hal, uint32_t time_us, uint32_t watchdog_timeout_us)
{
    memset(hal, 0, sizeof(*hal));
    hal->time_us = time_us;
    hal->watchdog_timeout_us = watchdog_timeout_us;
    hal->watchdog_last_kick_us = time_us;
}

static void update_pulse(skuba_kicker_hal_t *hal)
{
    if (hal->pulse_active && time_elapsed_us(hal->time_us, hal->pulse_start_us) >= hal->pulse_width_us) {
        hal->pulse_active = false;
    }
}

void kicker_hal_sim_set_time(skuba_kicker_hal_t *hal, uint32_t time_us)
{
    hal->time_us = time_us;
    if (hal->watchdog_timeout_us != 0u &&
        time_elapsed_us(time_us, hal->watchdog_last_kick_us) > hal->watchdog_timeout_us) {
        hal->watchdog_expired = true;
        hal->pulse_active = false; /* coils forced off */
    }
    update_pulse(hal);
}

void kicker_hal_sim_tick(skuba_kicker_hal_t *hal)
{
    if (hal->tick_pending) {
        ++hal->tick_overruns;
    }
    hal->tick_pending = true;
}

bool kicker_hal_sim_charger_on(const skuba_kicker_hal_t *hal)
{
    return hal->charger_cmd && !hal->pulse_active && !hal->watchdog_expired;
}

bool kicker_hal_sim_coil_on(const skuba_kicker_hal_t *hal, kicker_hal_coil_t coil)
{
    return hal->pulse_active && !hal->watchdog_expired && hal->pulse_coil == (uint8_t)coil;
}

/* ---- skuba/kicker_hal.h ---- */

uint32_t kicker_hal_time_us(const skuba_kicker_hal_t *hal) { return hal->time_us; }

bool kicker_hal_tick_take(skuba_kicker_hal_t *hal)
{
    const bool pending = hal->tick_pending;
    hal->tick_pending = false;
    return pending;
}

uint32_t kicker_hal_tick_overruns(const skuba_kicker_hal_t *hal) { return hal->tick_overruns; }

void kicker_hal_watchdog_kick(skuba_kicker_hal_t *hal)
{
    if (!hal->watchdog_expired) {
        hal->watchdog_last_kick_us = hal->time_us;
    }
}

bool kicker_hal_watchdog_expired(const skuba_kicker_hal_t *hal) { return hal->watchdog_expired; }

bool kicker_hal_reset_by_watchdog(const skuba_kicker_hal_t *hal) { return hal->reset_by_watchdog; }

void kicker_hal_cap_read(const skuba_kicker_hal_t *hal, kicker_hal_cap_t *out)
{
    out->counts = hal->cap_counts > KICKER_HAL_ADC_MAX ? (uint16_t)KICKER_HAL_ADC_MAX : hal->cap_counts;
    out->seq = hal->cap_seq;
}

bool kicker_hal_breakbeam(const skuba_kicker_hal_t *hal) { return hal->breakbeam_blocked; }

void kicker_hal_charger_enable(skuba_kicker_hal_t *hal, bool on) { hal->charger_cmd = on; }

bool kicker_hal_pulse_start(skuba_kicker_hal_t *hal, kicker_hal_coil_t coil, uint16_t width_us)
{
    update_pulse(hal);
    if ((coil != KICKER_HAL_COIL_KICK && coil != KICKER_HAL_COIL_CHIP) || width_us == 0u ||
        width_us > KICKER_HAL_PULSE_CAP_US || hal->pulse_active || hal->watchdog_expired) {
        ++hal->pulses_refused;
        return false;
    }
    hal->pulse_active = true;
    hal->pulse_coil = (uint8_t)coil;
    hal->pulse_width_us = width_us;
    hal->pulse_start_us = hal->time_us;
    ++hal->pulses[coil];
    return true;
}

bool kicker_hal_pulse_busy(const skuba_kicker_hal_t *hal)
{
    return hal->pulse_active && time_elapsed_us(hal->time_us, hal->pulse_start_us) < hal->pulse_width_us;
}

size_t kicker_hal_link_read(skuba_kicker_hal_t *hal, uint8_t *buf, size_t cap)
{
    return hal_sim_queue_pop(&hal->link_rx, buf, cap);
}

uint32_t kicker_hal_link_rx_dropped(const skuba_kicker_hal_t *hal) { return hal->link_rx.overruns; }

size_t kicker_hal_link_write(skuba_kicker_hal_t *hal, const uint8_t *buf, size_t len)
{
    return hal_sim_queue_push(&hal->link_tx, buf, len);
}
