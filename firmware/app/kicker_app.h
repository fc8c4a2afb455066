/*
 * The kicker board's loop over its HAL: what the kicker image's main() and the
 * simulator both call. Each 1 kHz tick: take the link bytes, read the capacitor ADC,
 * breakbeam and pulse timer, step the kicker state machine (kicker/kicker.h), drive the
 * charger and coils, send a status frame, kick the watchdog.
 */
#ifndef SKUBA_FW_APP_KICKER_APP_H
#define SKUBA_FW_APP_KICKER_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "kicker/kicker.h"
#include "skuba/kicker_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Status at least this often, also while no command arrives. */
#define KICKER_APP_STATUS_PERIOD_US 10000u

typedef struct {
    kicker_t kicker;
    uint32_t last_status_us;
    bool watchdog_reset;      /* the board restarted after a watchdog expiry */
    uint32_t link_rx_dropped; /* link bytes the UART dropped (receive overrun), wrapping */
} kicker_app_t;

/* Initialises the kicker state machine with `config` at the HAL's current time. */
bool kicker_app_init(kicker_app_t *app, const kicker_config_t *config, const skuba_kicker_hal_t *hal);

/* One tick when a period has begun (returns true); false and nothing done otherwise. */
bool kicker_app_tick(skuba_kicker_hal_t *hal, kicker_app_t *app);

#ifdef __cplusplus
}
#endif

#endif
