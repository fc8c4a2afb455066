#include "robot/radio.h"

#include <string.h>

/* Byte offsets (docs/radio_protocol.md). */
enum {
    OFS_ADDR = FRAME_OFS_BODY, /* 5: bits 3..0 robot id, bit 4 team, bits 7..5 zero */
    OFS_SEQ = 6,
    /* command */
    OFS_MODE = 7,  /* bits 1..0 mode, bit 2 clear faults, bits 7..3 zero */
    OFS_VALUE = 8, /* 4 x int16 */
    OFS_DRIBBLER = 16,
    OFS_KICK = 18, /* bits 1..0 device, bit 2 trigger, bit 3 force, bit 4 charge, bit 5 discharge */
    OFS_KICK_POWER = 19,
    /* feedback */
    OFS_WHEEL = 7, /* 4 x int16 */
    OFS_VX = 15,
    OFS_VY = 17,
    OFS_OMEGA = 19,
    OFS_BATTERY = 21,
    OFS_CAPACITOR = 23,
    OFS_STATUS = 24,
    OFS_FAULTS = 25,
    /* telemetry */
    OFS_TM_MOTOR_FAULTS = 6, /* 5 x uint16 */
    OFS_TM_KICKER_FAULTS = 16,
    OFS_TM_RADIO_REJECTED = 17,
    OFS_TM_RADIO_LOST = 19,
    OFS_TM_RADIO_TIMEOUTS = 21,
    OFS_TM_KICKER_REJECTED = 23,
    OFS_TM_KICKER_LOST = 25,
    OFS_TM_KICKER_LINK_LOSSES = 27,
    OFS_TM_TICK_OVERRUNS = 28,
    OFS_TM_RADIO_REPEATED = 29
};

#define ADDR_ID_MASK 0x0Fu
#define ADDR_TEAM_BIT 0x10u
#define MODE_MASK 0x03u
#define MODE_CLEAR_FAULTS_BIT 0x04u
#define MODE_KNOWN_BITS 0x07u
#define KICK_DEVICE_MASK 0x03u
#define KICK_TRIGGER_BIT 0x04u
#define KICK_FORCE_BIT 0x08u
#define KICK_CHARGE_BIT 0x10u
#define KICK_DISCHARGE_BIT 0x20u
#define KICK_KNOWN_BITS 0x3Fu
#define STATUS_KNOWN_BITS 0x07u

const frame_format_t radio_command_format = {
    .sync0 = RADIO_SYNC0,
    .sync1 = RADIO_SYNC1,
    .version = RADIO_VERSION,
    .type_count = 1u,
    .types = {RADIO_TYPE_COMMAND, 0u},
    .lengths = {RADIO_COMMAND_BYTES, 0u},
};

const frame_format_t radio_feedback_format = {
    .sync0 = RADIO_SYNC0,
    .sync1 = RADIO_SYNC1,
    .version = RADIO_VERSION,
    .type_count = 1u,
    .types = {RADIO_TYPE_FEEDBACK, 0u},
    .lengths = {RADIO_FEEDBACK_BYTES, 0u},
};

const frame_format_t radio_telemetry_format = {
    .sync0 = RADIO_SYNC0,
    .sync1 = RADIO_SYNC1,
    .version = RADIO_VERSION,
    .type_count = 1u,
    .types = {RADIO_TYPE_TELEMETRY, 0u},
    .lengths = {RADIO_TELEMETRY_BYTES, 0u},
};

const frame_format_t radio_uplink_format = {
    .sync0 = RADIO_SYNC0,
    .sync1 = RADIO_SYNC1,
    .version = RADIO_VERSION,
    .type_count = 2u,
    .types = {RADIO_TYPE_FEEDBACK, RADIO_TYPE_TELEMETRY},
    .lengths = {RADIO_FEEDBACK_BYTES, RADIO_TELEMETRY_BYTES},
};

static bool in_range(int32_t v, int32_t max) { return v >= -max && v <= max; }

static bool address_valid(uint8_t team, uint8_t robot_id)
{
    return team <= RADIO_TEAM_YELLOW && robot_id <= RADIO_ROBOT_ID_MAX;
}

static uint8_t address_byte(uint8_t team, uint8_t robot_id)
{
    return (uint8_t)((team ? ADDR_TEAM_BIT : 0u) | robot_id);
}

/* The four values of the command's mode, or false when the struct is inconsistent. */
static bool command_values(const radio_command_t *c, int16_t v[RADIO_WHEELS])
{
    bool ok = true;
    bool others_zero = true; /* fields of the other modes */
    for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
        v[i] = 0;
    }
    switch ((radio_mode_t)c->mode) {
    case RADIO_MODE_STOP:
        break;
    case RADIO_MODE_BODY:
        v[0] = c->vx_mm_s;
        v[1] = c->vy_mm_s;
        v[2] = c->omega_mrad_s;
        ok = in_range(c->vx_mm_s, RADIO_VXY_MAX_MM_S) && in_range(c->vy_mm_s, RADIO_VXY_MAX_MM_S) &&
             in_range(c->omega_mrad_s, RADIO_OMEGA_MAX_MRAD_S);
        break;
    case RADIO_MODE_WHEEL:
        for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
            v[i] = c->wheel_crad_s[i];
            ok = ok && in_range(c->wheel_crad_s[i], RADIO_WHEEL_MAX_CRAD_S);
        }
        break;
    case RADIO_MODE_DUTY:
        for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
            v[i] = c->duty_q15[i];
            ok = ok && in_range(c->duty_q15[i], RADIO_DUTY_MAX_Q15);
        }
        break;
    default:
        return false;
    }
    if (c->mode != RADIO_MODE_BODY) {
        others_zero = others_zero && c->vx_mm_s == 0 && c->vy_mm_s == 0 && c->omega_mrad_s == 0;
    }
    for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
        if (c->mode != RADIO_MODE_WHEEL) {
            others_zero = others_zero && c->wheel_crad_s[i] == 0;
        }
        if (c->mode != RADIO_MODE_DUTY) {
            others_zero = others_zero && c->duty_q15[i] == 0;
        }
    }
    return ok && others_zero;
}

static bool kick_valid(uint8_t device, uint8_t trigger, bool force, uint8_t power)
{
    if (device > RADIO_KICK_CHIP || trigger > RADIO_TRIGGER_BREAKBEAM) {
        return false;
    }
    if (device == RADIO_KICK_NONE) {
        return trigger == 0u && !force && power == 0u;
    }
    return true;
}

radio_result_t radio_encode_command(const radio_command_t *c, uint8_t out[RADIO_COMMAND_BYTES])
{
    int16_t v[RADIO_WHEELS];
    if (!address_valid(c->team, c->robot_id) || !command_values(c, v) ||
        !in_range(c->dribbler_rpm, RADIO_DRIBBLER_MAX_RPM) ||
        !kick_valid(c->kick_device, c->kick_trigger, c->kick_force, c->kick_power)) {
        return RADIO_BAD_FIELD;
    }
    out[OFS_ADDR] = address_byte(c->team, c->robot_id);
    out[OFS_SEQ] = c->sequence;
    out[OFS_MODE] = (uint8_t)(c->mode | (c->clear_faults ? MODE_CLEAR_FAULTS_BIT : 0u));
    for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
        frame_put_i16(&out[OFS_VALUE + 2u * i], v[i]);
    }
    frame_put_i16(&out[OFS_DRIBBLER], c->dribbler_rpm);
    out[OFS_KICK] =
        (uint8_t)(c->kick_device | (c->kick_trigger ? KICK_TRIGGER_BIT : 0u) |
                  (c->kick_force ? KICK_FORCE_BIT : 0u) | (c->charge_enable ? KICK_CHARGE_BIT : 0u) |
                  (c->discharge ? KICK_DISCHARGE_BIT : 0u));
    out[OFS_KICK_POWER] = c->kick_power;
    frame_seal(&radio_command_format, RADIO_TYPE_COMMAND, out, RADIO_COMMAND_BYTES);
    return RADIO_OK;
}

/* Decodes the body of a command whose envelope already checked. */
static radio_result_t decode_command_body(const uint8_t *f, radio_command_t *out)
{
    radio_command_t c;
    memset(&c, 0, sizeof c);
    const uint8_t addr = f[OFS_ADDR];
    const uint8_t mode = f[OFS_MODE];
    const uint8_t kick = f[OFS_KICK];
    if ((addr & (uint8_t) ~(ADDR_ID_MASK | ADDR_TEAM_BIT)) != 0u ||
        (mode & (uint8_t)~MODE_KNOWN_BITS) != 0u || (kick & (uint8_t)~KICK_KNOWN_BITS) != 0u) {
        return RADIO_BAD_FIELD;
    }
    c.team = (addr & ADDR_TEAM_BIT) ? RADIO_TEAM_YELLOW : RADIO_TEAM_BLUE;
    c.robot_id = addr & ADDR_ID_MASK;
    c.sequence = f[OFS_SEQ];
    c.mode = mode & MODE_MASK;
    c.clear_faults = (mode & MODE_CLEAR_FAULTS_BIT) != 0u;
    int16_t v[RADIO_WHEELS];
    for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
        v[i] = frame_get_i16(&f[OFS_VALUE + 2u * i]);
    }
    switch ((radio_mode_t)c.mode) {
    case RADIO_MODE_STOP:
        if (v[0] != 0 || v[1] != 0 || v[2] != 0 || v[3] != 0) {
            return RADIO_BAD_FIELD;
        }
        break;
    case RADIO_MODE_BODY:
        if (v[3] != 0) {
            return RADIO_BAD_FIELD;
        }
        c.vx_mm_s = v[0];
        c.vy_mm_s = v[1];
        c.omega_mrad_s = v[2];
        break;
    case RADIO_MODE_WHEEL:
        memcpy(c.wheel_crad_s, v, sizeof v);
        break;
    case RADIO_MODE_DUTY:
        memcpy(c.duty_q15, v, sizeof v);
        break;
    default:
        return RADIO_BAD_FIELD;
    }
    c.dribbler_rpm = frame_get_i16(&f[OFS_DRIBBLER]);
    c.kick_device = kick & KICK_DEVICE_MASK;
    c.kick_trigger = (kick & KICK_TRIGGER_BIT) ? RADIO_TRIGGER_BREAKBEAM : RADIO_TRIGGER_IMMEDIATE;
    c.kick_force = (kick & KICK_FORCE_BIT) != 0u;
    c.charge_enable = (kick & KICK_CHARGE_BIT) != 0u;
    c.discharge = (kick & KICK_DISCHARGE_BIT) != 0u;
    c.kick_power = f[OFS_KICK_POWER];
    int16_t check[RADIO_WHEELS];
    if (!command_values(&c, check) || !in_range(c.dribbler_rpm, RADIO_DRIBBLER_MAX_RPM) ||
        !kick_valid(c.kick_device, c.kick_trigger, c.kick_force, c.kick_power)) {
        return RADIO_BAD_FIELD;
    }
    *out = c;
    return RADIO_OK;
}

radio_result_t radio_decode_command(const uint8_t *frame, size_t len, radio_command_t *out)
{
    if (!frame_check(&radio_command_format, frame, len)) {
        return RADIO_BAD_FRAME;
    }
    return decode_command_body(frame, out);
}

static bool feedback_valid(const radio_feedback_t *fb)
{
    bool ok = address_valid(fb->team, fb->robot_id) && in_range(fb->vx_mm_s, RADIO_VXY_MAX_MM_S) &&
              in_range(fb->vy_mm_s, RADIO_VXY_MAX_MM_S) &&
              in_range(fb->omega_mrad_s, RADIO_OMEGA_MAX_MRAD_S) && fb->battery_mv <= RADIO_BATTERY_MAX_MV &&
              fb->capacitor_v <= RADIO_CAPACITOR_MAX_V && (fb->status & (uint8_t)~STATUS_KNOWN_BITS) == 0u &&
              (fb->fault_flags & (uint16_t) ~(uint16_t)RADIO_FAULT_ALL) == 0u;
    for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
        ok = ok && in_range(fb->wheel_crad_s[i], RADIO_WHEEL_MAX_CRAD_S);
    }
    return ok;
}

radio_result_t radio_encode_feedback(const radio_feedback_t *fb, uint8_t out[RADIO_FEEDBACK_BYTES])
{
    if (!feedback_valid(fb)) {
        return RADIO_BAD_FIELD;
    }
    out[OFS_ADDR] = address_byte(fb->team, fb->robot_id);
    out[OFS_SEQ] = fb->ack_sequence;
    for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
        frame_put_i16(&out[OFS_WHEEL + 2u * i], fb->wheel_crad_s[i]);
    }
    frame_put_i16(&out[OFS_VX], fb->vx_mm_s);
    frame_put_i16(&out[OFS_VY], fb->vy_mm_s);
    frame_put_i16(&out[OFS_OMEGA], fb->omega_mrad_s);
    frame_put_u16(&out[OFS_BATTERY], fb->battery_mv);
    out[OFS_CAPACITOR] = fb->capacitor_v;
    out[OFS_STATUS] = fb->status;
    frame_put_u16(&out[OFS_FAULTS], fb->fault_flags);
    frame_seal(&radio_feedback_format, RADIO_TYPE_FEEDBACK, out, RADIO_FEEDBACK_BYTES);
    return RADIO_OK;
}

static radio_result_t decode_feedback_body(const uint8_t *f, radio_feedback_t *out)
{
    radio_feedback_t fb;
    memset(&fb, 0, sizeof fb);
    const uint8_t addr = f[OFS_ADDR];
    if ((addr & (uint8_t) ~(ADDR_ID_MASK | ADDR_TEAM_BIT)) != 0u) {
        return RADIO_BAD_FIELD;
    }
    fb.team = (addr & ADDR_TEAM_BIT) ? RADIO_TEAM_YELLOW : RADIO_TEAM_BLUE;
    fb.robot_id = addr & ADDR_ID_MASK;
    fb.ack_sequence = f[OFS_SEQ];
    for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
        fb.wheel_crad_s[i] = frame_get_i16(&f[OFS_WHEEL + 2u * i]);
    }
    fb.vx_mm_s = frame_get_i16(&f[OFS_VX]);
    fb.vy_mm_s = frame_get_i16(&f[OFS_VY]);
    fb.omega_mrad_s = frame_get_i16(&f[OFS_OMEGA]);
    fb.battery_mv = frame_get_u16(&f[OFS_BATTERY]);
    fb.capacitor_v = f[OFS_CAPACITOR];
    fb.status = f[OFS_STATUS];
    fb.fault_flags = frame_get_u16(&f[OFS_FAULTS]);
    if (!feedback_valid(&fb)) {
        return RADIO_BAD_FIELD;
    }
    *out = fb;
    return RADIO_OK;
}

radio_result_t radio_decode_feedback(const uint8_t *frame, size_t len, radio_feedback_t *out)
{
    if (!frame_check(&radio_feedback_format, frame, len)) {
        return RADIO_BAD_FRAME;
    }
    return decode_feedback_body(frame, out);
}

static bool telemetry_valid(const radio_telemetry_t *t)
{
    bool ok = address_valid(t->team, t->robot_id);
    for (unsigned m = 0; m < RADIO_TELEMETRY_MOTORS; ++m) {
        ok = ok && (t->motor_faults[m] & (uint16_t) ~(uint16_t)RADIO_MOTOR_FAULT_ALL) == 0u;
    }
    return ok;
}

radio_result_t radio_encode_telemetry(const radio_telemetry_t *t, uint8_t out[RADIO_TELEMETRY_BYTES])
{
    if (!telemetry_valid(t)) {
        return RADIO_BAD_FIELD;
    }
    out[OFS_ADDR] = address_byte(t->team, t->robot_id);
    for (unsigned m = 0; m < RADIO_TELEMETRY_MOTORS; ++m) {
        frame_put_u16(&out[OFS_TM_MOTOR_FAULTS + 2u * m], t->motor_faults[m]);
    }
    out[OFS_TM_KICKER_FAULTS] = t->kicker_faults;
    frame_put_u16(&out[OFS_TM_RADIO_REJECTED], t->radio_rejected);
    frame_put_u16(&out[OFS_TM_RADIO_LOST], t->radio_bytes_lost);
    frame_put_u16(&out[OFS_TM_RADIO_TIMEOUTS], t->radio_timeouts);
    frame_put_u16(&out[OFS_TM_KICKER_REJECTED], t->kicker_rejected);
    frame_put_u16(&out[OFS_TM_KICKER_LOST], t->kicker_bytes_lost);
    out[OFS_TM_KICKER_LINK_LOSSES] = t->kicker_link_losses;
    out[OFS_TM_TICK_OVERRUNS] = t->tick_overruns;
    out[OFS_TM_RADIO_REPEATED] = t->radio_repeated;
    frame_seal(&radio_telemetry_format, RADIO_TYPE_TELEMETRY, out, RADIO_TELEMETRY_BYTES);
    return RADIO_OK;
}

radio_result_t radio_decode_telemetry(const uint8_t *frame, size_t len, radio_telemetry_t *out)
{
    if (!frame_check(&radio_telemetry_format, frame, len)) {
        return RADIO_BAD_FRAME;
    }
    radio_telemetry_t t;
    memset(&t, 0, sizeof t);
    const uint8_t addr = frame[OFS_ADDR];
    if ((addr & (uint8_t) ~(ADDR_ID_MASK | ADDR_TEAM_BIT)) != 0u) {
        return RADIO_BAD_FIELD;
    }
    t.team = (addr & ADDR_TEAM_BIT) ? RADIO_TEAM_YELLOW : RADIO_TEAM_BLUE;
    t.robot_id = addr & ADDR_ID_MASK;
    for (unsigned m = 0; m < RADIO_TELEMETRY_MOTORS; ++m) {
        t.motor_faults[m] = frame_get_u16(&frame[OFS_TM_MOTOR_FAULTS + 2u * m]);
    }
    t.kicker_faults = frame[OFS_TM_KICKER_FAULTS];
    t.radio_rejected = frame_get_u16(&frame[OFS_TM_RADIO_REJECTED]);
    t.radio_bytes_lost = frame_get_u16(&frame[OFS_TM_RADIO_LOST]);
    t.radio_timeouts = frame_get_u16(&frame[OFS_TM_RADIO_TIMEOUTS]);
    t.kicker_rejected = frame_get_u16(&frame[OFS_TM_KICKER_REJECTED]);
    t.kicker_bytes_lost = frame_get_u16(&frame[OFS_TM_KICKER_LOST]);
    t.kicker_link_losses = frame[OFS_TM_KICKER_LINK_LOSSES];
    t.tick_overruns = frame[OFS_TM_TICK_OVERRUNS];
    t.radio_repeated = frame[OFS_TM_RADIO_REPEATED];
    if (!telemetry_valid(&t)) {
        return RADIO_BAD_FIELD;
    }
    *out = t;
    return RADIO_OK;
}

static int16_t clamp16(int16_t v, int32_t max) { return (int16_t)clamp_i32(v, -max, max); }

void radio_feedback_clamp(radio_feedback_t *fb)
{
    fb->team = fb->team ? RADIO_TEAM_YELLOW : RADIO_TEAM_BLUE;
    fb->robot_id &= ADDR_ID_MASK;
    for (unsigned i = 0; i < RADIO_WHEELS; ++i) {
        fb->wheel_crad_s[i] = clamp16(fb->wheel_crad_s[i], RADIO_WHEEL_MAX_CRAD_S);
    }
    fb->vx_mm_s = clamp16(fb->vx_mm_s, RADIO_VXY_MAX_MM_S);
    fb->vy_mm_s = clamp16(fb->vy_mm_s, RADIO_VXY_MAX_MM_S);
    fb->omega_mrad_s = clamp16(fb->omega_mrad_s, RADIO_OMEGA_MAX_MRAD_S);
    if (fb->battery_mv > RADIO_BATTERY_MAX_MV) {
        fb->battery_mv = RADIO_BATTERY_MAX_MV;
    }
    if (fb->capacitor_v > RADIO_CAPACITOR_MAX_V) {
        fb->capacitor_v = RADIO_CAPACITOR_MAX_V;
    }
    fb->status &= STATUS_KNOWN_BITS;
    fb->fault_flags &= (uint16_t)RADIO_FAULT_ALL;
}

void radio_command_stop(radio_command_t *out, uint8_t team, uint8_t robot_id)
{
    memset(out, 0, sizeof(*out));
    out->team = team;
    out->robot_id = robot_id;
    out->mode = RADIO_MODE_STOP;
}

/* ---- parser ---- */

bool radio_parser_init(radio_parser_t *p, radio_role_t role, uint8_t team, uint8_t robot_id)
{
    memset(p, 0, sizeof(*p));
    const frame_format_t *format = role == RADIO_ROLE_HOST ? &radio_uplink_format : &radio_command_format;
    if (!frame_parser_init(&p->framer, format)) {
        return false;
    }
    p->role = (uint8_t)role;
    p->team = team;
    p->robot_id = robot_id;
    if (!address_valid(team, robot_id) || (role != RADIO_ROLE_ROBOT && role != RADIO_ROLE_HOST)) {
        p->framer.format.type_count = 0u; /* accepts nothing */
        return false;
    }
    return true;
}

bool radio_parser_feed_command(radio_parser_t *p, uint8_t byte, radio_command_t *out)
{
    if (p->role != RADIO_ROLE_ROBOT || p->framer.format.type_count == 0u ||
        !frame_parser_feed(&p->framer, byte)) {
        return false;
    }
    radio_command_t c;
    if (decode_command_body(p->framer.buf, &c) != RADIO_OK) {
        ++p->bad_field;
        return false;
    }
    if (c.team != p->team || c.robot_id != p->robot_id) {
        ++p->other_robot;
        return false;
    }
    ++p->accepted;
    *out = c;
    return true;
}

bool radio_parser_feed_feedback(radio_parser_t *p, uint8_t byte, radio_feedback_t *out)
{
    if (p->role != RADIO_ROLE_HOST || p->framer.format.type_count == 0u ||
        !frame_parser_feed(&p->framer, byte)) {
        return false;
    }
    if (p->framer.buf[FRAME_OFS_TYPE] == RADIO_TYPE_TELEMETRY) {
        ++p->telemetry; /* the frame stays in p->framer.buf for radio_decode_telemetry */
        return false;
    }
    radio_feedback_t fb;
    if (decode_feedback_body(p->framer.buf, &fb) != RADIO_OK) {
        ++p->bad_field;
        return false;
    }
    if (fb.team != p->team) {
        ++p->other_robot;
        return false;
    }
    ++p->accepted;
    *out = fb;
    return true;
}

void radio_parser_counters(const radio_parser_t *p, radio_counters_t *out)
{
    out->frame = p->framer.counters;
    out->bad_field = p->bad_field;
    out->other_robot = p->other_robot;
    out->accepted = p->accepted;
    out->telemetry = p->telemetry;
}

/* ---- robot-side receiver ---- */

bool radio_rx_init(radio_rx_t *rx, const radio_rx_config_t *config)
{
    memset(rx, 0, sizeof(*rx));
    rx->timeout_us = config->timeout_us ? config->timeout_us : RADIO_TIMEOUT_DEFAULT_US;
    const bool ok = radio_parser_init(&rx->parser, RADIO_ROLE_ROBOT, config->team, config->robot_id);
    radio_command_stop(&rx->last, config->team & 1u, config->robot_id & ADDR_ID_MASK);
    return ok;
}

void radio_rx_expire(radio_rx_t *rx, time_us_t now_us)
{
    if (rx->have_command && time_elapsed_us(now_us, rx->last_rx_us) > rx->timeout_us) {
        rx->have_command = false; /* expire now, so a counter wrap cannot revive it */
    }
}

unsigned radio_rx_feed(radio_rx_t *rx, const uint8_t *bytes, size_t n, time_us_t now_us)
{
    unsigned fresh = 0;
    radio_rx_expire(rx, now_us);
    for (size_t i = 0; i < n; ++i) {
        radio_command_t c;
        if (radio_parser_feed_command(&rx->parser, bytes[i], &c)) {
            /* Only a new sequence number is a new command: a repeated frame (a stuck
             * base station, a duplicate on air) must not keep the robot driving. */
            if (rx->have_sequence && c.sequence == rx->last.sequence) {
                ++rx->repeated;
                continue;
            }
            rx->last = c;
            rx->have_sequence = true;
            rx->have_command = true;
            rx->last_rx_us = now_us;
            ++fresh;
        }
    }
    return fresh;
}

bool radio_rx_active(const radio_rx_t *rx, time_us_t now_us)
{
    return rx->have_command && time_elapsed_us(now_us, rx->last_rx_us) <= rx->timeout_us;
}

void radio_rx_command(const radio_rx_t *rx, time_us_t now_us, radio_command_t *out)
{
    if (radio_rx_active(rx, now_us)) {
        *out = rx->last;
    } else {
        radio_command_stop(out, rx->parser.team, rx->parser.robot_id);
    }
}
