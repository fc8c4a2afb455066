/*
 * Writes the fuzzers' seed corpora from valid frames (encoded by the firmware codec):
 *   fuzz_seed_gen radio  <dir>   command frames of every mode, for this and other
 *                                robots, feedback frames, and a few back-to-back streams
 *   fuzz_seed_gen kicker <dir>   command and status frames, and board streams in the
 *                                fuzz_kicker_link.c format (control byte + link bytes)
 */
#include <stdio.h>
#include <string.h>

#include "kicker/link.h"
#include "robot/radio.h"

static int write_file(const char *dir, const char *name, const uint8_t *data, size_t len)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (!f) {
        perror(path);
        return 1;
    }
    const size_t n = fwrite(data, 1, len, f);
    fclose(f);
    return n == len ? 0 : 1;
}

static radio_command_t command(uint8_t id, uint8_t mode, int16_t v)
{
    radio_command_t c;
    memset(&c, 0, sizeof c);
    c.team = RADIO_TEAM_BLUE;
    c.robot_id = id;
    c.sequence = (uint8_t)(v & 0xFF);
    c.mode = mode;
    if (mode == RADIO_MODE_BODY) {
        c.vx_mm_s = v;
        c.vy_mm_s = (int16_t)-v;
        c.omega_mrad_s = (int16_t)(v * 3);
    } else if (mode == RADIO_MODE_WHEEL) {
        for (int i = 0; i < 4; ++i) {
            c.wheel_crad_s[i] = (int16_t)(v * (i + 1));
        }
    } else if (mode == RADIO_MODE_DUTY) {
        for (int i = 0; i < 4; ++i) {
            c.duty_q15[i] = (int16_t)(v * (4 - i));
        }
    }
    c.dribbler_rpm = (int16_t)(v * 2);
    c.kick_device = (uint8_t)(mode % 3);
    if (c.kick_device) {
        c.kick_trigger = mode & 1u;
        c.kick_power = (uint8_t)v;
    }
    c.charge_enable = true;
    return c;
}

static int radio_seeds(const char *dir)
{
    int err = 0;
    uint8_t stream[4 * RADIO_COMMAND_BYTES + RADIO_FEEDBACK_BYTES + RADIO_TELEMETRY_BYTES + 8];
    size_t sl = 0;
    for (uint8_t mode = 0; mode < 4; ++mode) {
        const uint8_t ids[2] = {5u, 9u};
        for (int k = 0; k < 2; ++k) {
            radio_command_t c = command(ids[k], mode, (int16_t)(1000 - 700 * mode));
            uint8_t f[RADIO_COMMAND_BYTES];
            if (radio_encode_command(&c, f) != RADIO_OK) {
                return 1;
            }
            char name[64];
            snprintf(name, sizeof name, "command_mode%u_robot%u", mode, ids[k]);
            err |= write_file(dir, name, f, sizeof f);
            if (k == 0) {
                memcpy(&stream[sl], f, sizeof f);
                sl += sizeof f;
            }
        }
    }
    radio_feedback_t fb;
    memset(&fb, 0, sizeof fb);
    fb.robot_id = 5;
    fb.ack_sequence = 17;
    fb.wheel_crad_s[0] = 2100;
    fb.vx_mm_s = 1200;
    fb.battery_mv = 15100;
    fb.capacitor_v = 210;
    fb.status = RADIO_STATUS_BALL;
    fb.fault_flags = RADIO_FAULT_KICKER_LINK;
    uint8_t f[RADIO_FEEDBACK_BYTES];
    if (radio_encode_feedback(&fb, f) != RADIO_OK) {
        return 1;
    }
    err |= write_file(dir, "feedback_robot5", f, sizeof f);
    memcpy(&stream[sl], f, sizeof f);
    sl += sizeof f;
    radio_telemetry_t tm;
    memset(&tm, 0, sizeof tm);
    tm.robot_id = 5;
    tm.motor_faults[1] = 1u;
    tm.kicker_faults = 2u;
    tm.radio_rejected = 3u;
    tm.radio_timeouts = 1u;
    tm.kicker_link_losses = 1u;
    tm.radio_repeated = 7u;
    uint8_t t[RADIO_TELEMETRY_BYTES];
    if (radio_encode_telemetry(&tm, t) != RADIO_OK) {
        return 1;
    }
    err |= write_file(dir, "telemetry_robot5", t, sizeof t);
    memcpy(&stream[sl], t, sizeof t);
    sl += sizeof t;
    const uint8_t junk[8] = {RADIO_SYNC0, RADIO_SYNC1, 22, 1, 1, 0xA5, 0x00, 0xFF};
    memcpy(&stream[sl], junk, sizeof junk);
    sl += sizeof junk;
    err |= write_file(dir, "stream_mixed", stream, sl);
    return err;
}

static int kicker_seeds(const char *dir)
{
    int err = 0;
    kicker_command_t c;
    memset(&c, 0, sizeof c);
    c.charge_enable = true;
    c.target_v = 200;
    uint8_t f[KLINK_COMMAND_BYTES];
    if (klink_encode_command(&c, f) != KLINK_OK) {
        return 1;
    }
    err |= write_file(dir, "command_charge", f, sizeof f);
    c.action = KLINK_ACTION_CHIP;
    c.kick_id = 1;
    c.pulse_us = 4000;
    c.on_breakbeam = true;
    if (klink_encode_command(&c, f) != KLINK_OK) {
        return 1;
    }
    err |= write_file(dir, "command_chip", f, sizeof f);

    kicker_status_t s;
    memset(&s, 0, sizeof s);
    s.state = KICKER_STATE_READY;
    s.flags = KLINK_STATUS_READY | KLINK_STATUS_LINK_OK;
    s.cap_dv = 2000;
    uint8_t g[KLINK_STATUS_BYTES];
    if (klink_encode_status(&s, g) != KLINK_OK) {
        return 1;
    }
    err |= write_file(dir, "status_ready", g, sizeof g);

    /* Board stream: ticks of (control byte with 14 link bytes: one command) that charge,
     * then kick with the ball (control bit 4), then lose the link (control 0x80). */
    uint8_t stream[1200];
    size_t n = 0;
    for (unsigned tick = 0; tick < 70u && n + 1u + KLINK_COMMAND_BYTES < sizeof stream; ++tick) {
        kicker_command_t k;
        memset(&k, 0, sizeof k);
        k.sequence = (uint8_t)tick;
        k.charge_enable = true;
        k.target_v = 150;
        if (tick >= 50u) {
            k.action = KLINK_ACTION_KICK;
            k.kick_id = 7;
            k.pulse_us = 3000;
            k.force = tick >= 60u;
        }
        if (klink_encode_command(&k, f) != KLINK_OK) {
            return 1;
        }
        stream[n++] = (uint8_t)(0x0Eu | (tick >= 40u ? 0x10u : 0u));
        memcpy(&stream[n], f, sizeof f);
        n += sizeof f;
    }
    for (unsigned tick = 0; tick < 10u; ++tick) {
        stream[n++] = 0x80u;
    }
    err |= write_file(dir, "board_stream", stream, n);
    return err;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s radio|kicker <dir>\n", argv[0]);
        return 2;
    }
    if (strcmp(argv[1], "radio") == 0) {
        return radio_seeds(argv[2]);
    }
    if (strcmp(argv[1], "kicker") == 0) {
        return kicker_seeds(argv[2]);
    }
    return 2;
}
