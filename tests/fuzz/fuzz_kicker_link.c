/*
 * libFuzzer target for the kicker link (kicker/link.h) and the kicker board behind it
 * (kicker/kicker.h).
 *
 * Properties checked on every input (a violation traps):
 *   - no crash and no undefined behaviour (-fsanitize=fuzzer,address,undefined);
 *   - whole-buffer decodes that succeed re-encode to the same bytes (both frame types);
 *   - fed byte by byte, accepted commands and status frames re-encode to their bytes,
 *     and a byte that completes no command leaves the kicker's latest command untouched;
 *   - the kicker board, fed the input as its link stream (with sensor readings drawn
 *     from the input too), never enables the charger outside CHARGING or without a
 *     link, never while a pulse runs, never pulses longer than its cap, and never fires
 *     a kick without the ball unless the command forced it.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "kicker/kicker.h"
#include "kicker/link.h"

#define CHECK(cond)                                                                                          \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            __builtin_trap();                                                                                \
        }                                                                                                    \
    } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_whole(const uint8_t *data, size_t size)
{
    kicker_command_t c;
    if (klink_decode_command(data, size, &c) == KLINK_OK) {
        uint8_t f[KLINK_COMMAND_BYTES];
        CHECK(klink_encode_command(&c, f) == KLINK_OK);
        CHECK(size == sizeof f && memcmp(f, data, sizeof f) == 0);
    }
    kicker_status_t s;
    if (klink_decode_status(data, size, &s) == KLINK_OK) {
        uint8_t f[KLINK_STATUS_BYTES];
        CHECK(klink_encode_status(&s, f) == KLINK_OK);
        CHECK(size == sizeof f && memcmp(f, data, sizeof f) == 0);
    }
}

static void check_parsers(const uint8_t *data, size_t size)
{
    klink_rx_t rx;
    klink_rx_init(&rx, 0u);
    klink_parser_t main_side;
    klink_parser_init(&main_side, KLINK_ROLE_MAIN);
    for (size_t i = 0; i < size; ++i) {
        const kicker_command_t before = rx.last;
        if (klink_rx_feed(&rx, &data[i], 1u, (uint32_t)i) == 1u) {
            uint8_t f[KLINK_COMMAND_BYTES];
            CHECK(klink_encode_command(&rx.last, f) == KLINK_OK);
            CHECK(memcmp(f, rx.parser.framer.buf, sizeof f) == 0);
        } else {
            CHECK(memcmp(&before, &rx.last, sizeof before) == 0);
        }
        kicker_status_t s;
        if (klink_feed_status(&main_side, data[i], &s)) {
            uint8_t f[KLINK_STATUS_BYTES];
            CHECK(klink_encode_status(&s, f) == KLINK_OK);
            CHECK(memcmp(f, main_side.framer.buf, sizeof f) == 0);
        }
    }
}

static void check_board(const uint8_t *data, size_t size)
{
    kicker_config_t cfg;
    kicker_config_default(&cfg);
    kicker_t k;
    uint32_t t = 0xFFFFF000u;
    CHECK(kicker_init(&k, &cfg, t));
    uint32_t x = (uint32_t)size * 2654435761u + 1u; /* sensor noise, from the input */
    int32_t cap = 0;
    uint16_t seq = 0;
    bool busy = false;
    uint32_t pulse_end = t;
    size_t i = 0;
    while (i < size) {
        /* One tick: a control byte, then up to 15 link bytes. */
        const uint8_t ctl = data[i++];
        size_t n = ctl & 0x0Fu;
        if (n > size - i) {
            n = size - i;
        }
        t += (ctl & 0x80u) ? 20000u : 1000u;
        kicker_feed_link(&k, &data[i], n, t);
        i += n;
        x = x * 1664525u + 1013904223u;
        if (busy && time_reached(t, pulse_end)) {
            busy = false;
        }
        if ((ctl & 0x40u) == 0u) {
            ++seq; /* else the ADC misses a conversion */
        }
        if (ctl & 0x20u) {
            cap = (int32_t)(x >> 20); /* a jump anywhere in 0..4095 */
        }
        kicker_inputs_t in = {t, (uint16_t)cap, seq, (ctl & 0x10u) != 0u, busy, false};
        const bool was_ball = k.ball;
        kicker_outputs_t out;
        kicker_step(&k, &in, &out);
        const bool link_ok = (k.conditions & KC_LINK_OK) != 0u;
        CHECK(!out.charger_enable || (k.state == KICKER_STATE_CHARGING && link_ok));
        CHECK(!(out.charger_enable && busy));
        CHECK(k.state < KICKER_STATE_COUNT);
        if (out.pulse_start) {
            CHECK(!busy);
            CHECK(out.pulse_us > 0u && out.pulse_us <= cfg.max_pulse_us &&
                  out.pulse_us <= KICKER_PULSE_HARD_MAX_US);
            if (k.state == KICKER_STATE_KICKING) {
                CHECK(link_ok && (was_ball || k.ball || k.link.last.force));
            } else {
                CHECK(k.state == KICKER_STATE_DISCHARGING && out.pulse_us == cfg.discharge_pulse_us);
            }
            busy = true;
            pulse_end = t + out.pulse_us;
        }
        if (out.charger_enable) {
            cap += 40;
        }
        uint8_t f[KLINK_STATUS_BYTES];
        CHECK(kicker_status_frame(&k, f) == KLINK_STATUS_BYTES);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    check_whole(data, size);
    check_parsers(data, size);
    check_board(data, size);
    return 0;
}
