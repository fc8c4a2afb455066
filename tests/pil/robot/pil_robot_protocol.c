/*
 * Processor-in-the-loop run of the radio parser, the kinematics and the kicker state
 * machine over a deterministic input sequence. The "= " digests must be identical on the
 * host and on rv32; the "# " lines give the retired instructions per parsed frame, per
 * kinematics call and per kicker tick on the soft core (qemu -icount, exact).
 */
#include <string.h>

#include "common/crc16.h"
#include "kicker/kicker.h"
#include "kicker/link.h"
#include "pil.h"
#include "robot/kinematics.h"
#include "robot/radio.h"

typedef struct {
    uint32_t s;
} lcg_t;

static uint32_t next(lcg_t *g)
{
    g->s = g->s * 1664525u + 1013904223u;
    return g->s >> 8;
}

static int32_t range(lcg_t *g, int32_t lo, int32_t hi)
{
    return lo + (int32_t)(next(g) % (uint32_t)(hi - lo + 1));
}

typedef struct {
    uint32_t total;
    uint32_t max;
    uint32_t n;
} cost_t;

static void cost_add(cost_t *c, uint32_t v)
{
    c->total += v;
    c->max = v > c->max ? v : c->max;
    ++c->n;
}

static void cost_print(const char *mean_name, const char *max_name, const cost_t *c)
{
    if (pil_counts_instructions() && c->n > 0u) {
        pil_info_u32(mean_name, c->total / c->n);
        pil_info_u32(max_name, c->max);
    }
}

static void run_radio(void)
{
    lcg_t g = {12345u};
    radio_parser_t p;
    PIL_CHECK(radio_parser_init(&p, RADIO_ROLE_ROBOT, RADIO_TEAM_BLUE, 5u));
    pil_digest_t d;
    pil_digest_init(&d);
    cost_t parse = {0, 0, 0};
    cost_t encode = {0, 0, 0};
    unsigned sent_valid = 0, accepted = 0;
    for (unsigned i = 0; i < 400u; ++i) {
        radio_command_t c;
        memset(&c, 0, sizeof c);
        c.team = RADIO_TEAM_BLUE;
        c.robot_id = (next(&g) % 4u == 0u) ? (uint8_t)(next(&g) % 16u) : 5u;
        c.sequence = (uint8_t)i;
        c.mode = (uint8_t)(next(&g) % 4u);
        if (c.mode == RADIO_MODE_BODY) {
            c.vx_mm_s = (int16_t)range(&g, -RADIO_VXY_MAX_MM_S, RADIO_VXY_MAX_MM_S);
            c.vy_mm_s = (int16_t)range(&g, -RADIO_VXY_MAX_MM_S, RADIO_VXY_MAX_MM_S);
            c.omega_mrad_s = (int16_t)range(&g, -RADIO_OMEGA_MAX_MRAD_S, RADIO_OMEGA_MAX_MRAD_S);
        } else if (c.mode == RADIO_MODE_WHEEL) {
            for (unsigned w = 0; w < 4u; ++w) {
                c.wheel_crad_s[w] = (int16_t)range(&g, -RADIO_WHEEL_MAX_CRAD_S, RADIO_WHEEL_MAX_CRAD_S);
            }
        } else if (c.mode == RADIO_MODE_DUTY) {
            for (unsigned w = 0; w < 4u; ++w) {
                c.duty_q15[w] = (int16_t)range(&g, -RADIO_DUTY_MAX_Q15, RADIO_DUTY_MAX_Q15);
            }
        }
        c.dribbler_rpm = (int16_t)range(&g, -RADIO_DRIBBLER_MAX_RPM, RADIO_DRIBBLER_MAX_RPM);
        c.kick_device = (uint8_t)(next(&g) % 3u);
        if (c.kick_device != RADIO_KICK_NONE) {
            c.kick_trigger = (uint8_t)(next(&g) % 2u);
            c.kick_power = (uint8_t)next(&g);
        }
        c.charge_enable = (next(&g) & 1u) != 0u;
        uint8_t f[RADIO_COMMAND_BYTES];
        const uint32_t e0 = pil_instret();
        const radio_result_t r = radio_encode_command(&c, f);
        cost_add(&encode, pil_instret() - e0);
        PIL_CHECK(r == RADIO_OK);
        const unsigned kind = next(&g) % 8u;
        if (kind == 0u) {
            f[next(&g) % RADIO_COMMAND_BYTES] ^= (uint8_t)(1u << (next(&g) % 8u)); /* corrupt */
        }
        if (kind == 1u) { /* leading garbage */
            const unsigned n = next(&g) % 10u;
            for (unsigned k = 0; k < n; ++k) {
                radio_command_t dummy;
                (void)radio_parser_feed_command(&p, (uint8_t)next(&g), &dummy);
            }
        }
        const bool for_me = kind != 0u && c.robot_id == 5u;
        sent_valid += for_me ? 1u : 0u;
        radio_command_t got;
        bool ok = false;
        const uint32_t t0 = pil_instret();
        for (unsigned k = 0; k < RADIO_COMMAND_BYTES; ++k) {
            ok = radio_parser_feed_command(&p, f[k], &got) || ok;
        }
        const uint32_t used = pil_instret() - t0;
        if (kind >= 2u && c.robot_id == 5u) {
            cost_add(&parse, used); /* clean frames for this robot only */
        }
        if (ok) {
            ++accepted;
            pil_digest_u32(&d, (uint32_t)got.sequence | ((uint32_t)got.mode << 8));
            pil_digest_u32(&d,
                           (uint32_t)(uint16_t)got.vx_mm_s | ((uint32_t)(uint16_t)got.omega_mrad_s << 16));
            pil_digest_u32(&d, (uint32_t)(uint16_t)got.wheel_crad_s[2] |
                                   ((uint32_t)(uint16_t)got.duty_q15[1] << 16));
            pil_digest_u32(&d, (uint32_t)(uint16_t)got.dribbler_rpm | ((uint32_t)got.kick_power << 16));
        }
    }
    radio_counters_t k;
    radio_parser_counters(&p, &k);
    PIL_CHECK(k.accepted == accepted);
    PIL_CHECK(accepted >= sent_valid * 9u / 10u);
    pil_digest_u32(&d, k.frame.skipped_bytes);
    pil_digest_u32(&d, k.frame.bad_crc + 256u * k.frame.bad_length + 65536u * k.frame.bad_type);
    pil_digest_u32(&d, k.other_robot + 256u * k.bad_field);
    pil_result_u32hex("radio_digest", d.h);
    pil_result_i32("radio_accepted", (int32_t)accepted);
    pil_result_i32("radio_other_robot", (int32_t)k.other_robot);
    if (pil_counts_instructions()) { /* breakdown: the CRC alone, and decoding a whole frame */
        uint8_t f[RADIO_COMMAND_BYTES];
        radio_command_t c;
        radio_command_stop(&c, RADIO_TEAM_BLUE, 5u);
        PIL_CHECK(radio_encode_command(&c, f) == RADIO_OK);
        uint32_t t0 = pil_instret();
        const uint16_t crc = crc16_ccitt(f, RADIO_COMMAND_BYTES - 2u);
        pil_info_u32("instructions_crc16_20_bytes", pil_instret() - t0);
        PIL_CHECK(crc == frame_get_u16(&f[RADIO_COMMAND_BYTES - 2u]));
        t0 = pil_instret();
        PIL_CHECK(radio_decode_command(f, sizeof f, &c) == RADIO_OK);
        pil_info_u32("instructions_radio_decode_command_whole_frame", pil_instret() - t0);
    }
    cost_print("instructions_radio_parse_22_byte_frame_mean", "instructions_radio_parse_22_byte_frame_max",
               &parse);
    cost_print("instructions_radio_encode_command_mean", "instructions_radio_encode_command_max", &encode);
}

static void run_kinematics(void)
{
    lcg_t g = {777u};
    pil_digest_t d;
    pil_digest_init(&d);
    cost_t fwd = {0, 0, 0}, inv = {0, 0, 0};
    unsigned saturated = 0;
    for (unsigned i = 0; i < 500u; ++i) {
        kin_body_q16_t b;
        b.vx_m_s_q16 = kin_q16_from_milli(range(&g, -5000, 5000));
        b.vy_m_s_q16 = kin_q16_from_milli(range(&g, -5000, 5000));
        b.omega_rad_s_q16 = kin_q16_from_milli(range(&g, -30000, 30000));
        kin_wheels_q16_t w;
        const uint32_t t0 = pil_instret();
        const bool sat = kin_body_to_wheels_limited(&b, 150 * 65536, &w);
        cost_add(&fwd, pil_instret() - t0);
        saturated += sat ? 1u : 0u;
        kin_body_q16_t back;
        const uint32_t t1 = pil_instret();
        kin_wheels_to_body(&w, &back);
        cost_add(&inv, pil_instret() - t1);
        for (unsigned k = 0; k < KIN_WHEELS; ++k) {
            PIL_CHECK(abs_i32(w.rad_s_q16[k]) <= 150 * 65536);
            pil_digest_u32(&d, (uint32_t)w.rad_s_q16[k]);
        }
        if (!sat) { /* round trip within 2^-12 m/s */
            PIL_CHECK(abs_i32(back.vx_m_s_q16 - b.vx_m_s_q16) < 16);
            PIL_CHECK(abs_i32(back.vy_m_s_q16 - b.vy_m_s_q16) < 16);
        }
        pil_digest_u32(&d, (uint32_t)back.vx_m_s_q16);
        pil_digest_u32(&d, (uint32_t)back.vy_m_s_q16);
        pil_digest_u32(&d, (uint32_t)back.omega_rad_s_q16);
    }
    pil_result_u32hex("kinematics_digest", d.h);
    pil_result_i32("kinematics_saturated", (int32_t)saturated);
    cost_print("instructions_kin_body_to_wheels_limited_mean", "instructions_kin_body_to_wheels_limited_max",
               &fwd);
    cost_print("instructions_kin_wheels_to_body_mean", "instructions_kin_wheels_to_body_max", &inv);
}

static void run_kicker(void)
{
    kicker_config_t cfg;
    kicker_config_default(&cfg);
    kicker_t k;
    uint32_t t = 0xFFFF0000u; /* the clock wraps during the run */
    PIL_CHECK(kicker_init(&k, &cfg, t));
    pil_digest_t d;
    pil_digest_init(&d);
    cost_t step = {0, 0, 0}, link = {0, 0, 0};
    kicker_command_t cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.charge_enable = true;
    cmd.target_v = 200;
    int32_t cap = 0; /* ADC counts */
    uint16_t seq = 0;
    uint32_t pulse_end = t;
    bool busy = false;
    unsigned pulses = 0, visited = 0;
    for (unsigned i = 0; i < 6000u; ++i) {
        t += 1000u;
        /* Script: kick requests, ball in and out, a link cut, a discharge command. */
        const bool link_up = !(i >= 3000u && i < 3400u);
        if (i % 500u == 100u) {
            cmd.action = (i / 500u) % 2u ? KLINK_ACTION_CHIP : KLINK_ACTION_KICK;
            cmd.pulse_us = (uint16_t)(1000u + 700u * (i / 500u));
            cmd.on_breakbeam = (i / 500u) % 3u != 0u;
            cmd.kick_id = (uint8_t)(cmd.kick_id + 1u);
        }
        cmd.discharge = i >= 5000u && i < 5600u;
        const bool beam = (i % 700u) > 350u;
        if (link_up) {
            uint8_t f[KLINK_COMMAND_BYTES];
            cmd.sequence = (uint8_t)i;
            PIL_CHECK(klink_encode_command(&cmd, f) == KLINK_OK);
            const uint32_t t0 = pil_instret();
            kicker_feed_link(&k, f, sizeof f, t);
            cost_add(&link, pil_instret() - t0);
        }
        if (busy && time_reached(t, pulse_end)) {
            busy = false;
        }
        ++seq;
        kicker_inputs_t in = {t, (uint16_t)cap, seq, beam, busy, false};
        kicker_outputs_t out;
        const uint32_t t1 = pil_instret();
        kicker_step(&k, &in, &out);
        cost_add(&step, pil_instret() - t1);
        PIL_CHECK(!(out.charger_enable && busy));
        PIL_CHECK(!out.pulse_start || out.pulse_us <= cfg.max_pulse_us);
        if (out.charger_enable) {
            cap += 40;
        }
        if (out.pulse_start) {
            ++pulses;
            busy = true;
            pulse_end = t + out.pulse_us;
            cap -= (int32_t)out.pulse_us / 20;
            cap = cap < 0 ? 0 : cap;
        }
        visited |= 1u << k.state;
        pil_digest_u32(&d,
                       (uint32_t)k.state | ((uint32_t)k.faults << 8) | ((uint32_t)out.charger_enable << 24));
        pil_digest_u32(&d, out.pulse_start ? out.pulse_us : 0u);
    }
    PIL_CHECK((visited & 0x1Fu) == 0x1Fu); /* SAFE, CHARGING, READY, KICKING, DISCHARGING */
    pil_result_u32hex("kicker_digest", d.h);
    pil_result_i32("kicker_pulses", (int32_t)pulses);
    pil_result_i32("kicker_kicks", (int32_t)k.kicks);
    pil_result_i32("kicker_states_visited", (int32_t)visited);
    cost_print("instructions_kicker_step_mean", "instructions_kicker_step_max", &step);
    cost_print("instructions_kicker_link_parse_14_byte_frame_mean",
               "instructions_kicker_link_parse_14_byte_frame_max", &link);
}

int main(void)
{
    run_radio();
    run_kinematics();
    run_kicker();
    return pil_finish();
}
