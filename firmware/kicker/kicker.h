/*
 * Kicker board firmware: capacitor charging, kick and chip pulses, and their interlocks,
 * as an explicit, table-driven state machine (docs/kicker.md draws it).
 *
 * Each tick the board calls kicker_feed_link() with the bytes from the main board, then
 * kicker_step() with its sensor readings; kicker_step() evaluates the condition bits
 * (kicker_conditions()), looks the transition up in a constant table (kicker_next_state)
 * and produces the outputs. Safety rules it keeps:
 *   - the charger is on only in CHARGING: never while a pulse runs or settles, never in
 *     FAULT, never without a link, never with a stale voltage reading;
 *   - charging stops at the target voltage and resumes below target - hysteresis; the
 *     target is capped at max_target_dv; above overvoltage_dv a fault latches and the
 *     capacitor is discharged;
 *   - a pulse is at most min(command, max_pulse_us, KICKER_PULSE_HARD_MAX_US) long, and
 *     the hardware pulse timer ends it on its own;
 *   - a kick fires only with the ball in the (debounced) breakbeam unless forced, and
 *     only from a fresh capacitor reading of at least min_kick_dv; an immediate kick
 *     that cannot fire is refused; one pulse per new kick id; a pulse the pulse timer
 *     refuses is a PULSE fault, not a kick;
 *   - any latched fault empties the capacitor (link up or not), unless the discharge
 *     itself failed; a rising CLEAR flag in the command clears the latched faults;
 *   - no new conversion from the capacitor ADC within stale_us: fault, charger off;
 *   - charge-progress watchdog: while charging, the voltage must rise by
 *     progress_min_dv every progress_window_us, or a fault latches;
 *   - link loss (no valid command for link_timeout_us) or a discharge command empties
 *     the capacitor with short pulses down to safe_dv (bounded by discharge_timeout_us).
 */
#ifndef SKUBA_FW_KICKER_H
#define SKUBA_FW_KICKER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common/fixed.h"
#include "kicker/link.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KICKER_PULSE_HARD_MAX_US 10000u /* no configuration can exceed this */

/* Condition bits evaluated each tick (inputs of the transition table). */
enum {
    KC_LINK_OK = 1u << 0,            /* valid command within the link timeout */
    KC_CHARGE_EN = 1u << 1,          /* command: charge */
    KC_DISCHARGE_REQ = 1u << 2,      /* command: discharge */
    KC_FAULT = 1u << 3,              /* a latched fault is set */
    KC_OVERVOLT = 1u << 4,           /* the overvoltage fault is latched */
    KC_AT_TARGET = 1u << 5,          /* voltage >= target */
    KC_BELOW_RECHARGE = 1u << 6,     /* voltage < target - hysteresis */
    KC_FIRE = 1u << 7,               /* a new kick request may fire now (ball or force) */
    KC_PULSE_DONE = 1u << 8,         /* pulse ended and settled */
    KC_SAFE_V = 1u << 9,             /* voltage <= safe_dv (and the reading is fresh) */
    KC_DISCHARGE_TIMEOUT = 1u << 10, /* discharging for longer than discharge_timeout_us */
    KC_DISCHARGE_FAILED = 1u << 11,  /* the discharge-timeout fault is latched */
    KC_CLEAR_REQ = 1u << 12,         /* command: clear faults (rising edge) */
    KC_COUNT_BITS = 13
};

/* One row: in state `from`, when every `require` bit is set and no `forbid` bit is set,
 * go to `to`. Rows are tried in order; the first match wins; no match: stay. */
typedef struct {
    uint8_t from;
    uint8_t to;
    uint16_t require;
    uint16_t forbid;
} kicker_transition_t;

extern const kicker_transition_t kicker_transitions[];
extern const size_t kicker_transition_count;

/* Pure table lookup: the next state, and the index of the row that matched (or
 * kicker_transition_count when none did) in *row (may be NULL). */
uint8_t kicker_next_state(uint8_t state, uint16_t conditions, size_t *row);

typedef struct {
    uint16_t cap_mv_per_count;     /* ADC scale: capacitor mV per count */
    uint16_t max_target_dv;        /* highest target accepted (0.1 V) */
    uint16_t overvoltage_dv;       /* fault above this */
    uint16_t hysteresis_dv;        /* recharge below target - hysteresis */
    uint16_t safe_dv;              /* discharge ends at or below this */
    uint32_t stale_us;             /* ADC must convert at least this often */
    uint32_t progress_window_us;   /* charge-progress watchdog window */
    uint16_t progress_min_dv;      /* minimum rise per window while charging */
    uint16_t max_pulse_us;         /* <= KICKER_PULSE_HARD_MAX_US */
    uint32_t pulse_settle_us;      /* wait after a pulse before charging again */
    uint32_t pulse_stuck_us;       /* pulse timer still busy this long after its end: fault */
    uint16_t discharge_pulse_us;   /* one discharge pulse */
    uint32_t discharge_period_us;  /* between discharge pulses */
    uint32_t discharge_timeout_us; /* discharge must reach safe_dv within this */
    uint32_t debounce_us;          /* breakbeam must be stable this long */
    uint32_t link_timeout_us;      /* no valid command for this long: link lost */
    uint16_t min_kick_dv;          /* no kick below this capacitor voltage (0.1 V) */
} kicker_config_t;

/* Defaults for the board (docs/kicker.md): 250 V max target, 265 V overvoltage, 10 V
 * hysteresis, 30 V safe, 5 ms stale, 2 V per 250 ms progress, 8 ms max pulse. */
void kicker_config_default(kicker_config_t *c);

/* Sensor readings of one tick. */
typedef struct {
    time_us_t now_us;
    uint16_t cap_counts; /* latest capacitor ADC result */
    uint16_t cap_seq;    /* conversion counter: changes with every new conversion */
    bool breakbeam_raw;  /* true: beam interrupted (ball present), not debounced */
    bool pulse_busy;     /* the hardware pulse timer is running */
    bool watchdog_reset; /* the board restarted after a watchdog expiry */
} kicker_inputs_t;

typedef enum { KICKER_COIL_KICK = 0, KICKER_COIL_CHIP = 1 } kicker_coil_t;

/* Outputs of one tick. */
typedef struct {
    bool charger_enable;
    bool pulse_start;   /* start one pulse now */
    uint8_t pulse_coil; /* kicker_coil_t */
    uint16_t pulse_us;
    bool pulse_is_kick; /* the pulse is a kick (not a discharge pulse) */
} kicker_outputs_t;

typedef struct {
    kicker_config_t config;
    klink_rx_t link;
    uint8_t state;       /* kicker_state_t */
    uint16_t faults;     /* KICKER_FAULT_* (latched and live) */
    uint16_t conditions; /* of the latest step */
    uint16_t cap_dv;     /* latest reading, 0.1 V */
    uint16_t cap_seq;
    time_us_t cap_seen_us; /* when cap_seq last changed */
    bool cap_stale;        /* no conversion within stale_us since then */
    bool ball;             /* debounced breakbeam */
    bool beam_changing;
    time_us_t beam_since_us;
    uint8_t last_kick_id; /* id of the last kick executed or refused */
    bool armed;           /* a breakbeam kick waits for the ball */
    bool link_was_ok;
    bool clear_was_set;
    time_us_t state_since_us;
    time_us_t pulse_start_us;
    uint16_t pulse_us;     /* width of the running pulse */
    time_us_t progress_us; /* charge-progress checkpoint */
    uint16_t progress_dv;
    time_us_t discharge_pulse_us; /* time of the latest discharge pulse */
    uint32_t kicks;               /* kick pulses started (wraps) */
    uint32_t refused;             /* kicks refused by the interlock */
    uint32_t pulse_refused;       /* pulses the pulse timer did not start (kick: a PULSE fault) */
} kicker_t;

/* Returns false (and keeps the board safe: it never charges or fires) when the
 * configuration is inconsistent, e.g. max_pulse_us above the hard cap. */
bool kicker_init(kicker_t *k, const kicker_config_t *config, time_us_t now_us);

/* Bytes received from the main board since the previous call. */
void kicker_feed_link(kicker_t *k, const uint8_t *bytes, size_t n, time_us_t now_us);

/* One tick. */
void kicker_step(kicker_t *k, const kicker_inputs_t *in, kicker_outputs_t *out);

/* Tells the state machine whether the pulse timer started the pulse `out` asked for
 * (kicker_hal_pulse_start's result). A refused kick pulse is not a kick: it is taken
 * back from `kicks`, counted in `pulse_refused` and latches KICKER_FAULT_PULSE. */
void kicker_pulse_result(kicker_t *k, const kicker_outputs_t *out, bool started);

/* The status frame to send after this tick; returns KLINK_STATUS_BYTES. */
size_t kicker_status_frame(const kicker_t *k, uint8_t out[KLINK_STATUS_BYTES]);
void kicker_status(const kicker_t *k, kicker_status_t *out);

#ifdef __cplusplus
}
#endif

#endif
