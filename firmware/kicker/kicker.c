#include "kicker/kicker.h"

#include <string.h>

#define SAFE KICKER_STATE_SAFE
#define CHARGING KICKER_STATE_CHARGING
#define READY KICKER_STATE_READY
#define KICKING KICKER_STATE_KICKING
#define DISCHARGING KICKER_STATE_DISCHARGING
#define FAULT KICKER_STATE_FAULT

/* The whole behaviour, one row per transition (docs/kicker.md draws it). */
const kicker_transition_t kicker_transitions[] = {
    /* from       to           require                          forbid */
    {SAFE, FAULT, KC_FAULT, 0u},
    {SAFE, DISCHARGING, 0u, KC_LINK_OK | KC_SAFE_V},
    {SAFE, DISCHARGING, KC_DISCHARGE_REQ, KC_SAFE_V},
    {SAFE, CHARGING, KC_LINK_OK | KC_CHARGE_EN, KC_DISCHARGE_REQ},

    {CHARGING, FAULT, KC_FAULT, 0u},
    {CHARGING, DISCHARGING, 0u, KC_LINK_OK},
    {CHARGING, DISCHARGING, KC_DISCHARGE_REQ, 0u},
    {CHARGING, SAFE, 0u, KC_CHARGE_EN},
    {CHARGING, KICKING, KC_FIRE, 0u},
    {CHARGING, READY, KC_AT_TARGET, 0u},

    {READY, FAULT, KC_FAULT, 0u},
    {READY, DISCHARGING, 0u, KC_LINK_OK},
    {READY, DISCHARGING, KC_DISCHARGE_REQ, 0u},
    {READY, SAFE, 0u, KC_CHARGE_EN},
    {READY, KICKING, KC_FIRE, 0u},
    {READY, CHARGING, KC_BELOW_RECHARGE, 0u},

    {KICKING, FAULT, KC_FAULT, 0u},
    {KICKING, SAFE, KC_PULSE_DONE, 0u},

    {DISCHARGING, SAFE, KC_SAFE_V, 0u},
    {DISCHARGING, FAULT, KC_DISCHARGE_TIMEOUT, 0u},
    {DISCHARGING, CHARGING, KC_LINK_OK | KC_CHARGE_EN, KC_DISCHARGE_REQ | KC_FAULT},

    {FAULT, SAFE, KC_CLEAR_REQ, KC_FAULT},
    /* A fault empties the capacitor, link or not, unless discharging is what failed. */
    {FAULT, DISCHARGING, 0u, KC_SAFE_V | KC_DISCHARGE_FAILED},
};

_Static_assert(KC_COUNT_BITS <= 16, "the condition bits fit a uint16_t");
_Static_assert(KICKER_STATE_COUNT <= 256, "states fit a uint8_t");

const size_t kicker_transition_count = sizeof kicker_transitions / sizeof kicker_transitions[0];

/* The rows of state s are kicker_transitions[first_row[s] .. first_row[s + 1] - 1]: the
 * table holds each state's rows together, in the order of the states, so the lookup tries
 * only the rows of its state (no other row can match), in order. tests/unit/robot/
 * test_kicker.cpp compares the lookup with a scan of every row for every state and set of
 * conditions. */
static const uint8_t first_row[KICKER_STATE_COUNT + 1] = {0u, 4u, 10u, 16u, 18u, 21u, 23u};
_Static_assert(sizeof kicker_transitions / sizeof kicker_transitions[0] == 23u,
               "first_row names the rows of every state");

uint8_t kicker_next_state(uint8_t state, uint16_t conditions, size_t *row)
{
    if (state < KICKER_STATE_COUNT) {
        for (size_t i = first_row[state]; i < first_row[state + 1u]; ++i) {
            const kicker_transition_t *t = &kicker_transitions[i];
            if ((conditions & t->require) == t->require && (conditions & t->forbid) == 0u) {
                if (row) {
                    *row = i;
                }
                return t->to;
            }
        }
    }
    if (row) {
        *row = kicker_transition_count;
    }
    return state < KICKER_STATE_COUNT ? state : (uint8_t)FAULT;
}

void kicker_config_default(kicker_config_t *c)
{
    memset(c, 0, sizeof(*c));
    c->cap_mv_per_count = 75u; /* 12-bit ADC, 307 V full scale */
    c->max_target_dv = 2500u;
    c->overvoltage_dv = 2650u;
    c->hysteresis_dv = 100u;
    c->safe_dv = 300u;
    c->stale_us = 5000u;
    c->progress_window_us = 250000u;
    c->progress_min_dv = 20u;
    c->max_pulse_us = 8000u;
    c->pulse_settle_us = 2000u;
    c->pulse_stuck_us = 5000u;
    c->discharge_pulse_us = 300u;
    c->discharge_period_us = 10000u;
    c->discharge_timeout_us = 10000000u;
    c->debounce_us = 1000u;
    c->link_timeout_us = KLINK_TIMEOUT_DEFAULT_US;
    c->min_kick_dv = 1000u;
}

static bool config_valid(const kicker_config_t *c)
{
    return c->cap_mv_per_count > 0u && c->max_pulse_us <= KICKER_PULSE_HARD_MAX_US &&
           c->discharge_pulse_us <= c->max_pulse_us && c->max_target_dv < c->overvoltage_dv &&
           c->overvoltage_dv <= KLINK_CAP_MAX_DV && c->hysteresis_dv < c->max_target_dv &&
           c->safe_dv < c->max_target_dv && c->min_kick_dv <= c->max_target_dv && c->stale_us > 0u &&
           c->progress_window_us > 0u && c->discharge_period_us > 0u && c->discharge_timeout_us > 0u &&
           c->link_timeout_us > 0u;
}

bool kicker_init(kicker_t *k, const kicker_config_t *config, time_us_t now_us)
{
    memset(k, 0, sizeof(*k));
    k->config = *config;
    k->state = SAFE;
    k->state_since_us = now_us;
    k->cap_seen_us = now_us;
    klink_rx_init(&k->link, config->link_timeout_us);
    if (!config_valid(config)) {
        /* Unusable: the condition evaluation never lets it charge or fire. */
        k->config.max_pulse_us = 0u;
        k->config.discharge_pulse_us = 0u;
        k->faults = KICKER_FAULT_PULSE;
        k->state = FAULT;
        return false;
    }
    return true;
}

void kicker_feed_link(kicker_t *k, const uint8_t *bytes, size_t n, time_us_t now_us)
{
    (void)klink_rx_feed(&k->link, bytes, n, now_us);
}

static void debounce_beam(kicker_t *k, bool raw, time_us_t now)
{
    if (raw == k->ball) {
        k->beam_changing = false;
        return;
    }
    if (!k->beam_changing) {
        k->beam_changing = true;
        k->beam_since_us = now;
    }
    if (time_elapsed_us(now, k->beam_since_us) >= k->config.debounce_us) {
        k->ball = raw;
        k->beam_changing = false;
    }
}

static uint16_t pulse_width(const kicker_t *k, uint16_t requested)
{
    uint16_t w = requested;
    if (w > k->config.max_pulse_us) {
        w = k->config.max_pulse_us;
    }
    if (w > KICKER_PULSE_HARD_MAX_US) {
        w = KICKER_PULSE_HARD_MAX_US;
    }
    return w;
}

void kicker_step(kicker_t *k, const kicker_inputs_t *in, kicker_outputs_t *out)
{
    const kicker_config_t *cfg = &k->config;
    const time_us_t now = in->now_us;
    memset(out, 0, sizeof(*out));

    /* The command in force: the latest one while the link is up, else "nothing". */
    klink_rx_expire(&k->link, now); /* no counter wrap revives an old command */
    const bool link_ok = klink_rx_ok(&k->link, now);
    kicker_command_t cmd;
    memset(&cmd, 0, sizeof cmd);
    if (link_ok) {
        cmd = k->link.last;
        if (!k->link_was_ok) {
            k->last_kick_id = cmd.kick_id; /* a kick never fires from the first command */
        }
    }
    k->link_was_ok = link_ok;

    /* Faults: a rising clear flag clears the latched ones, then the causes are checked. */
    const bool clear_edge = cmd.clear_faults && !k->clear_was_set;
    k->clear_was_set = cmd.clear_faults;
    if (clear_edge) {
        k->faults &= (uint16_t) ~(uint16_t)(KICKER_FAULT_LATCHED | KICKER_FAULT_KICK_REFUSED);
    }
    k->faults = (uint16_t)((k->faults & ~(uint16_t)(KICKER_FAULT_LINK_LOST | KICKER_FAULT_WATCHDOG)) |
                           (link_ok ? 0u : KICKER_FAULT_LINK_LOST) |
                           (in->watchdog_reset ? KICKER_FAULT_WATCHDOG : 0u));

    /* Capacitor voltage and its freshness. */
    if (in->cap_seq != k->cap_seq) {
        k->cap_seq = in->cap_seq;
        k->cap_seen_us = now;
        k->cap_stale = false;
    } else if (time_elapsed_us(now, k->cap_seen_us) > cfg->stale_us) {
        k->cap_stale = true; /* stays stale until a new conversion, whatever the counter does */
    }
    const bool stale = k->cap_stale;
    uint32_t cap_dv = ((uint32_t)in->cap_counts * cfg->cap_mv_per_count + 50u) / 100u;
    if (cap_dv > KLINK_CAP_MAX_DV) {
        cap_dv = KLINK_CAP_MAX_DV;
    }
    k->cap_dv = (uint16_t)cap_dv;
    if (stale) {
        k->faults |= KICKER_FAULT_STALE_VOLTAGE;
    } else if (cap_dv > cfg->overvoltage_dv) {
        k->faults |= KICKER_FAULT_OVERVOLTAGE;
    }

    debounce_beam(k, in->breakbeam_raw, now);

    uint32_t target_dv = (uint32_t)cmd.target_v * 10u;
    if (target_dv > cfg->max_target_dv) {
        target_dv = cfg->max_target_dv;
    }

    /* Charge-progress watchdog. */
    if (k->state == CHARGING && time_elapsed_us(now, k->progress_us) >= cfg->progress_window_us) {
        if (cap_dv < target_dv && cap_dv < (uint32_t)k->progress_dv + cfg->progress_min_dv) {
            k->faults |= KICKER_FAULT_CHARGE_TIMEOUT;
        }
        k->progress_us = now;
        k->progress_dv = (uint16_t)cap_dv;
    }

    /* The pulse of the KICKING state. */
    const uint32_t since_pulse = time_elapsed_us(now, k->pulse_start_us);
    const bool pulse_done = !in->pulse_busy && since_pulse >= (uint32_t)k->pulse_us + cfg->pulse_settle_us;
    if (k->state == KICKING && in->pulse_busy && since_pulse >= (uint32_t)k->pulse_us + cfg->pulse_stuck_us) {
        k->faults |= KICKER_FAULT_PULSE;
    }

    /* The kick request: one pulse per new id, only with the ball unless forced. */
    const bool fault = (k->faults & KICKER_FAULT_LATCHED) != 0u;
    const bool pending = link_ok && cmd.action != KLINK_ACTION_NONE && cmd.kick_id != k->last_kick_id;
    const bool can_fire_state = k->state == CHARGING || k->state == READY;
    const bool ball_ok = k->ball || cmd.force;
    /* Minimum-voltage interlock: no kick from a capacitor below min_kick_dv or from an
     * unknown voltage; no pulse of zero width. */
    const bool volt_ok = !stale && cap_dv >= cfg->min_kick_dv;
    bool fire = false;
    bool armed = false;
    if (pending) {
        if (ball_ok && volt_ok && can_fire_state && !fault && pulse_width(k, cmd.pulse_us) > 0u) {
            fire = true;
        } else if (cmd.on_breakbeam) {
            armed = true; /* waits for the ball (or for the state to allow it) */
        } else {
            k->last_kick_id = cmd.kick_id; /* an immediate kick that cannot fire now is dropped */
            k->faults |= KICKER_FAULT_KICK_REFUSED;
            ++k->refused;
        }
    }

    const bool discharge_timeout =
        k->state == DISCHARGING && time_elapsed_us(now, k->state_since_us) > cfg->discharge_timeout_us;

    uint16_t c = 0u;
    c |= link_ok ? KC_LINK_OK : 0u;
    c |= cmd.charge_enable && cfg->max_pulse_us > 0u ? KC_CHARGE_EN : 0u;
    c |= cmd.discharge ? KC_DISCHARGE_REQ : 0u;
    c |= (k->faults & KICKER_FAULT_LATCHED) ? KC_FAULT : 0u;
    c |= (k->faults & KICKER_FAULT_OVERVOLTAGE) ? KC_OVERVOLT : 0u;
    c |= !stale && cap_dv >= target_dv ? KC_AT_TARGET : 0u;
    c |= stale || cap_dv + cfg->hysteresis_dv < target_dv ? KC_BELOW_RECHARGE : 0u;
    c |= fire ? KC_FIRE : 0u;
    c |= pulse_done ? KC_PULSE_DONE : 0u;
    c |= !stale && cap_dv <= cfg->safe_dv ? KC_SAFE_V : 0u;
    c |= discharge_timeout ? KC_DISCHARGE_TIMEOUT : 0u;
    c |= (k->faults & KICKER_FAULT_DISCHARGE_TIMEOUT) ? KC_DISCHARGE_FAILED : 0u;
    c |= clear_edge ? KC_CLEAR_REQ : 0u;
    k->conditions = c;

    const uint8_t next = kicker_next_state(k->state, c, NULL);
    if (next != k->state) {
        if (k->state == DISCHARGING && next == FAULT && discharge_timeout) {
            k->faults |= KICKER_FAULT_DISCHARGE_TIMEOUT;
        }
        k->state_since_us = now;
        if (next == CHARGING) {
            k->progress_us = now;
            k->progress_dv = (uint16_t)cap_dv;
        }
        if (next == DISCHARGING) {
            k->discharge_pulse_us = now - cfg->discharge_period_us; /* first pulse at once */
        }
        if (next == KICKING) {
            k->last_kick_id = cmd.kick_id;
            k->pulse_us = pulse_width(k, cmd.pulse_us);
            k->pulse_start_us = now;
            armed = false;
            if (k->pulse_us > 0u && !in->pulse_busy) {
                ++k->kicks;
                out->pulse_start = true;
                out->pulse_is_kick = true;
                out->pulse_coil = cmd.action == KLINK_ACTION_CHIP ? KICKER_COIL_CHIP : KICKER_COIL_KICK;
                out->pulse_us = k->pulse_us;
            } else {
                /* the pulse timer is still busy: no kick happened, a pulse fault */
                ++k->pulse_refused;
                k->faults |= KICKER_FAULT_PULSE;
            }
        }
        k->state = next;
    }

    out->charger_enable = k->state == CHARGING;
    if (k->state == DISCHARGING && !in->pulse_busy && cfg->discharge_pulse_us > 0u &&
        time_elapsed_us(now, k->discharge_pulse_us) >= cfg->discharge_period_us) {
        k->discharge_pulse_us = now;
        out->pulse_start = true;
        out->pulse_coil = KICKER_COIL_KICK;
        out->pulse_us = pulse_width(k, cfg->discharge_pulse_us);
    }
    if (armed) {
        k->faults &= (uint16_t) ~(uint16_t)KICKER_FAULT_KICK_REFUSED;
    }
    k->armed = armed;
}

void kicker_pulse_result(kicker_t *k, const kicker_outputs_t *out, bool started)
{
    if (!out->pulse_start || started) {
        return;
    }
    ++k->pulse_refused;
    if (out->pulse_is_kick) {
        --k->kicks; /* counted when requested: it never happened */
        k->faults |= KICKER_FAULT_PULSE;
    }
}

void kicker_status(const kicker_t *k, kicker_status_t *out)
{
    memset(out, 0, sizeof(*out));
    out->ack_sequence = k->link.last.sequence;
    out->state = k->state;
    out->flags =
        (uint8_t)((k->ball ? KLINK_STATUS_BALL : 0u) | (k->state == CHARGING ? KLINK_STATUS_CHARGING : 0u) |
                  (k->state == READY ? KLINK_STATUS_READY : 0u) |
                  ((k->conditions & KC_LINK_OK) ? KLINK_STATUS_LINK_OK : 0u) |
                  (k->armed ? KLINK_STATUS_ARMED : 0u));
    out->cap_dv = k->cap_dv;
    out->faults = (uint16_t)(k->faults & KICKER_FAULT_ALL);
    out->last_kick_id = k->last_kick_id;
}

size_t kicker_status_frame(const kicker_t *k, uint8_t out[KLINK_STATUS_BYTES])
{
    kicker_status_t s;
    kicker_status(k, &s);
    return klink_encode_status(&s, out) == KLINK_OK ? KLINK_STATUS_BYTES : 0u;
}
