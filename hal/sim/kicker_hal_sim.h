/*
 * The simulator side of the kicker board's HAL: one board's FPGA cores as a plain struct.
 *
 * The simulator (the "plant") writes the capacitor ADC result and the breakbeam, moves
 * link bytes through the byte queues, and reads the charger and coil outputs; the
 * firmware sees them through skuba/kicker_hal.h exactly as on the board: the pulse timer
 * ends pulses by itself and gates the charger off meanwhile, the watchdog forces the
 * charger and coils off when not kicked in time. Nothing here is global.
 */
#ifndef SKUBA_KICKER_HAL_SIM_H
#define SKUBA_KICKER_HAL_SIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "hal_sim.h" /* hal_sim_queue_t */
#include "skuba/kicker_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

struct skuba_kicker_hal {
    uint32_t time_us;
    bool tick_pending;
    uint32_t tick_overruns;

    uint32_t watchdog_timeout_us; /* 0 disables */
    uint32_t watchdog_last_kick_us;
    bool watchdog_expired;  /* latched until kicker_hal_sim_init */
    bool reset_by_watchdog; /* set by the plant to model a restart after an expiry */

    /* plant -> sensors */
    uint16_t cap_counts; /* 0..KICKER_HAL_ADC_MAX */
    uint16_t cap_seq;    /* the plant increments it with every conversion */
    bool breakbeam_blocked;

    /* firmware -> power stage */
    bool charger_cmd; /* as written; see kicker_hal_sim_charger_on() */
    bool pulse_active;
    uint8_t pulse_coil;
    uint16_t pulse_width_us;
    uint32_t pulse_start_us;
    uint32_t pulses[2]; /* pulses started per coil */
    uint32_t pulses_refused;

    hal_sim_queue_t link_rx; /* main board -> kicker board */
    hal_sim_queue_t link_tx; /* kicker board -> main board */
};

/* Powers up one kicker board: charger off, no pulse, queues empty, watchdog armed. */
void kicker_hal_sim_init(skuba_kicker_hal_t *hal, uint32_t time_us, uint32_t watchdog_timeout_us);

/* Advances the clock: ends a pulse whose width has elapsed, evaluates the watchdog. */
void kicker_hal_sim_set_time(skuba_kicker_hal_t *hal, uint32_t time_us);

/* Starts a tick period (the 1 kHz timer fired). */
void kicker_hal_sim_tick(skuba_kicker_hal_t *hal);

/* What the power stage does: the charger runs only when commanded, no pulse runs and
 * the watchdog has not expired; a coil is energised only during its pulse. */
bool kicker_hal_sim_charger_on(const skuba_kicker_hal_t *hal);
bool kicker_hal_sim_coil_on(const skuba_kicker_hal_t *hal, kicker_hal_coil_t coil);

#ifdef __cplusplus
}
#endif

#endif
