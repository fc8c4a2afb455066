/*
 * libFuzzer target for the radio protocol (robot/radio.h).
 *
 * Properties checked on every input (a violation traps):
 *   - no crash and no undefined behaviour (built with -fsanitize=fuzzer,address,undefined);
 *   - a whole-buffer decode that succeeds re-encodes to exactly the same bytes;
 *   - fed byte by byte, every command the robot accepts is addressed to it and
 *     re-encodes to the bytes of the frame it came from; a byte that completes no frame
 *     for this robot (garbage, broken frames, frames for any other robot or team) never
 *     changes the robot's receiver state (latest command, validity, timestamp);
 *   - a frame accepted by another robot's parser is never accepted by this robot's;
 *   - feedback frames the host accepts re-encode to the same bytes;
 *   - telemetry (protocol v2): a whole-buffer decode that succeeds re-encodes to the same
 *     bytes, and every telemetry frame the host parser counts decodes only if it re-encodes
 *     to its own bytes (the host's path: radio_parser_feed_feedback, then
 *     radio_decode_telemetry on the parser's buffer).
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "robot/radio.h"

#define CHECK(cond)                                                                                          \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            __builtin_trap();                                                                                \
        }                                                                                                    \
    } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    radio_command_t c;
    if (radio_decode_command(data, size, &c) == RADIO_OK) {
        uint8_t f[RADIO_COMMAND_BYTES];
        CHECK(radio_encode_command(&c, f) == RADIO_OK);
        CHECK(size == sizeof f && memcmp(f, data, sizeof f) == 0);
    }
    radio_feedback_t fb;
    if (radio_decode_feedback(data, size, &fb) == RADIO_OK) {
        uint8_t f[RADIO_FEEDBACK_BYTES];
        CHECK(radio_encode_feedback(&fb, f) == RADIO_OK);
        CHECK(size == sizeof f && memcmp(f, data, sizeof f) == 0);
    }

    radio_telemetry_t tm;
    if (radio_decode_telemetry(data, size, &tm) == RADIO_OK) {
        uint8_t f[RADIO_TELEMETRY_BYTES];
        CHECK(radio_encode_telemetry(&tm, f) == RADIO_OK);
        CHECK(size == sizeof f && memcmp(f, data, sizeof f) == 0);
    }

    radio_rx_t me;
    const radio_rx_config_t cfg = {RADIO_TEAM_BLUE, 5u, 0u};
    CHECK(radio_rx_init(&me, &cfg));
    radio_parser_t other;
    CHECK(radio_parser_init(&other, RADIO_ROLE_ROBOT, RADIO_TEAM_BLUE, 9u));
    radio_parser_t host;
    CHECK(radio_parser_init(&host, RADIO_ROLE_HOST, RADIO_TEAM_BLUE, 0u));

    uint32_t now = 0xFFFFFFF0u; /* wraps during long inputs */
    for (size_t i = 0; i < size; ++i) {
        now += 997u;
        const radio_command_t last = me.last;
        const bool had = me.have_command;
        const time_us_t last_us = me.last_rx_us;
        const bool active_before = radio_rx_active(&me, now);

        radio_command_t oc;
        const bool other_got = radio_parser_feed_command(&other, data[i], &oc);
        const unsigned got = radio_rx_feed(&me, &data[i], 1u, now);
        CHECK(got <= 1u);
        if (got == 1u) {
            CHECK(!other_got);
            CHECK(me.last.team == RADIO_TEAM_BLUE && me.last.robot_id == 5u);
            CHECK(me.have_command && me.last_rx_us == now);
            uint8_t f[RADIO_COMMAND_BYTES];
            CHECK(radio_encode_command(&me.last, f) == RADIO_OK);
            CHECK(me.parser.framer.frame_len == sizeof f && memcmp(f, me.parser.framer.buf, sizeof f) == 0);
        } else {
            CHECK(memcmp(&last, &me.last, sizeof last) == 0);
            CHECK(me.last_rx_us == last_us);
            /* validity may only drop by the timeout, never change otherwise */
            CHECK(me.have_command == had || (had && !active_before));
        }
        if (other_got) {
            CHECK(oc.robot_id == 9u);
        }

        radio_feedback_t hf;
        const uint32_t telemetry_before = host.telemetry;
        if (radio_parser_feed_feedback(&host, data[i], &hf)) {
            CHECK(hf.team == RADIO_TEAM_BLUE);
            uint8_t f[RADIO_FEEDBACK_BYTES];
            CHECK(radio_encode_feedback(&hf, f) == RADIO_OK);
            CHECK(host.framer.frame_len == sizeof f && memcmp(f, host.framer.buf, sizeof f) == 0);
        } else if (host.telemetry != telemetry_before) {
            CHECK(host.telemetry == telemetry_before + 1u);
            radio_telemetry_t ht;
            if (radio_decode_telemetry(host.framer.buf, host.framer.frame_len, &ht) == RADIO_OK) {
                uint8_t f[RADIO_TELEMETRY_BYTES];
                CHECK(radio_encode_telemetry(&ht, f) == RADIO_OK);
                CHECK(host.framer.frame_len == sizeof f && memcmp(f, host.framer.buf, sizeof f) == 0);
            }
        }
    }
    radio_counters_t k;
    radio_parser_counters(&me.parser, &k);
    CHECK(k.frame.frames == k.accepted + k.bad_field + k.other_robot);
    return 0;
}
