#include "kicker/link.h"

#include <string.h>

enum {
    /* command */
    OFS_SEQ = FRAME_OFS_BODY, /* 5 */
    OFS_FLAGS = 6,            /* bit0 charge, bit1 discharge, bit2 force, bit3 on breakbeam, bit4 clear */
    OFS_TARGET_V = 7,
    OFS_ACTION = 8,
    OFS_KICK_ID = 9,
    OFS_PULSE_US = 10,
    /* status */
    OFS_ACK = 5,
    OFS_STATE = 6,
    OFS_STATUS_FLAGS = 7,
    OFS_CAP_DV = 8,
    OFS_FAULTS = 10,
    OFS_LAST_KICK = 12
};

#define CMD_CHARGE 0x01u
#define CMD_DISCHARGE 0x02u
#define CMD_FORCE 0x04u
#define CMD_BREAKBEAM 0x08u
#define CMD_CLEAR 0x10u
#define CMD_KNOWN 0x1Fu
#define STATUS_KNOWN 0x1Fu

const frame_format_t klink_command_format = {
    .sync0 = KLINK_SYNC0,
    .sync1 = KLINK_SYNC1,
    .version = KLINK_VERSION,
    .type_count = 1u,
    .types = {KLINK_TYPE_COMMAND, 0u},
    .lengths = {KLINK_COMMAND_BYTES, 0u},
};

const frame_format_t klink_status_format = {
    .sync0 = KLINK_SYNC0,
    .sync1 = KLINK_SYNC1,
    .version = KLINK_VERSION,
    .type_count = 1u,
    .types = {KLINK_TYPE_STATUS, 0u},
    .lengths = {KLINK_STATUS_BYTES, 0u},
};

static bool command_valid(const kicker_command_t *c)
{
    if (c->target_v > KLINK_TARGET_MAX_V || c->action > KLINK_ACTION_CHIP ||
        c->pulse_us > KLINK_PULSE_MAX_US) {
        return false;
    }
    if (c->action == KLINK_ACTION_NONE) {
        return c->pulse_us == 0u && !c->force && !c->on_breakbeam;
    }
    return true;
}

static bool status_valid(const kicker_status_t *s)
{
    return s->state < KICKER_STATE_COUNT && (s->flags & (uint8_t)~STATUS_KNOWN) == 0u &&
           s->cap_dv <= KLINK_CAP_MAX_DV && (s->faults & (uint16_t) ~(uint16_t)KICKER_FAULT_ALL) == 0u;
}

klink_result_t klink_encode_command(const kicker_command_t *c, uint8_t out[KLINK_COMMAND_BYTES])
{
    if (!command_valid(c)) {
        return KLINK_BAD_FIELD;
    }
    out[OFS_SEQ] = c->sequence;
    out[OFS_FLAGS] = (uint8_t)((c->charge_enable ? CMD_CHARGE : 0u) | (c->discharge ? CMD_DISCHARGE : 0u) |
                               (c->force ? CMD_FORCE : 0u) | (c->on_breakbeam ? CMD_BREAKBEAM : 0u) |
                               (c->clear_faults ? CMD_CLEAR : 0u));
    out[OFS_TARGET_V] = c->target_v;
    out[OFS_ACTION] = c->action;
    out[OFS_KICK_ID] = c->kick_id;
    frame_put_u16(&out[OFS_PULSE_US], c->pulse_us);
    frame_seal(&klink_command_format, KLINK_TYPE_COMMAND, out, KLINK_COMMAND_BYTES);
    return KLINK_OK;
}

static klink_result_t decode_command_body(const uint8_t *f, kicker_command_t *out)
{
    const uint8_t flags = f[OFS_FLAGS];
    if ((flags & (uint8_t)~CMD_KNOWN) != 0u) {
        return KLINK_BAD_FIELD;
    }
    kicker_command_t c;
    memset(&c, 0, sizeof c);
    c.sequence = f[OFS_SEQ];
    c.charge_enable = (flags & CMD_CHARGE) != 0u;
    c.discharge = (flags & CMD_DISCHARGE) != 0u;
    c.force = (flags & CMD_FORCE) != 0u;
    c.on_breakbeam = (flags & CMD_BREAKBEAM) != 0u;
    c.clear_faults = (flags & CMD_CLEAR) != 0u;
    c.target_v = f[OFS_TARGET_V];
    c.action = f[OFS_ACTION];
    c.kick_id = f[OFS_KICK_ID];
    c.pulse_us = frame_get_u16(&f[OFS_PULSE_US]);
    if (!command_valid(&c)) {
        return KLINK_BAD_FIELD;
    }
    *out = c;
    return KLINK_OK;
}

klink_result_t klink_decode_command(const uint8_t *frame, size_t len, kicker_command_t *out)
{
    if (!frame_check(&klink_command_format, frame, len)) {
        return KLINK_BAD_FRAME;
    }
    return decode_command_body(frame, out);
}

klink_result_t klink_encode_status(const kicker_status_t *s, uint8_t out[KLINK_STATUS_BYTES])
{
    if (!status_valid(s)) {
        return KLINK_BAD_FIELD;
    }
    out[OFS_ACK] = s->ack_sequence;
    out[OFS_STATE] = s->state;
    out[OFS_STATUS_FLAGS] = s->flags;
    frame_put_u16(&out[OFS_CAP_DV], s->cap_dv);
    frame_put_u16(&out[OFS_FAULTS], s->faults);
    out[OFS_LAST_KICK] = s->last_kick_id;
    frame_seal(&klink_status_format, KLINK_TYPE_STATUS, out, KLINK_STATUS_BYTES);
    return KLINK_OK;
}

static klink_result_t decode_status_body(const uint8_t *f, kicker_status_t *out)
{
    kicker_status_t s;
    memset(&s, 0, sizeof s);
    s.ack_sequence = f[OFS_ACK];
    s.state = f[OFS_STATE];
    s.flags = f[OFS_STATUS_FLAGS];
    s.cap_dv = frame_get_u16(&f[OFS_CAP_DV]);
    s.faults = frame_get_u16(&f[OFS_FAULTS]);
    s.last_kick_id = f[OFS_LAST_KICK];
    if (!status_valid(&s)) {
        return KLINK_BAD_FIELD;
    }
    *out = s;
    return KLINK_OK;
}

klink_result_t klink_decode_status(const uint8_t *frame, size_t len, kicker_status_t *out)
{
    if (!frame_check(&klink_status_format, frame, len)) {
        return KLINK_BAD_FRAME;
    }
    return decode_status_body(frame, out);
}

uint16_t klink_pulse_from_power(uint8_t power, uint16_t max_pulse_us)
{
    if (max_pulse_us > KLINK_PULSE_MAX_US) {
        max_pulse_us = KLINK_PULSE_MAX_US;
    }
    return (uint16_t)(((uint32_t)power * max_pulse_us + 127u) / 255u);
}

/* ---- parser ---- */

void klink_parser_init(klink_parser_t *p, klink_role_t role)
{
    memset(p, 0, sizeof(*p));
    p->role = (uint8_t)role;
    (void)frame_parser_init(&p->framer,
                            role == KLINK_ROLE_MAIN ? &klink_status_format : &klink_command_format);
}

bool klink_feed_command(klink_parser_t *p, uint8_t byte, kicker_command_t *out)
{
    if (p->role != KLINK_ROLE_KICKER || !frame_parser_feed(&p->framer, byte)) {
        return false;
    }
    kicker_command_t c;
    if (decode_command_body(p->framer.buf, &c) != KLINK_OK) {
        ++p->bad_field;
        return false;
    }
    ++p->accepted;
    *out = c;
    return true;
}

bool klink_feed_status(klink_parser_t *p, uint8_t byte, kicker_status_t *out)
{
    if (p->role != KLINK_ROLE_MAIN || !frame_parser_feed(&p->framer, byte)) {
        return false;
    }
    kicker_status_t s;
    if (decode_status_body(p->framer.buf, &s) != KLINK_OK) {
        ++p->bad_field;
        return false;
    }
    ++p->accepted;
    *out = s;
    return true;
}

void klink_parser_counters(const klink_parser_t *p, klink_counters_t *out)
{
    out->frame = p->framer.counters;
    out->bad_field = p->bad_field;
    out->accepted = p->accepted;
}

/* ---- kicker-board receiver ---- */

void klink_rx_init(klink_rx_t *rx, uint32_t timeout_us)
{
    memset(rx, 0, sizeof(*rx));
    klink_parser_init(&rx->parser, KLINK_ROLE_KICKER);
    rx->timeout_us = timeout_us ? timeout_us : KLINK_TIMEOUT_DEFAULT_US;
}

bool klink_rx_ok(const klink_rx_t *rx, time_us_t now_us)
{
    return rx->have_command && time_elapsed_us(now_us, rx->last_rx_us) <= rx->timeout_us;
}

void klink_rx_expire(klink_rx_t *rx, time_us_t now_us)
{
    if (rx->have_command && !klink_rx_ok(rx, now_us)) {
        rx->have_command = false; /* expire now, so a counter wrap cannot revive it */
    }
}

unsigned klink_rx_feed(klink_rx_t *rx, const uint8_t *bytes, size_t n, time_us_t now_us)
{
    klink_rx_expire(rx, now_us);
    unsigned accepted = 0;
    for (size_t i = 0; i < n; ++i) {
        kicker_command_t c;
        if (klink_feed_command(&rx->parser, bytes[i], &c)) {
            rx->last = c;
            rx->have_command = true;
            rx->last_rx_us = now_us;
            ++accepted;
        }
    }
    return accepted;
}

/* ---- main-board driver ---- */

void kicker_driver_init(kicker_driver_t *d, const kicker_driver_config_t *config)
{
    memset(d, 0, sizeof(*d));
    klink_parser_init(&d->parser, KLINK_ROLE_MAIN);
    d->timeout_us = config->timeout_us ? config->timeout_us : KLINK_TIMEOUT_DEFAULT_US;
}

bool kicker_driver_link_ok(const kicker_driver_t *d, time_us_t now_us)
{
    return d->have_status && time_elapsed_us(now_us, d->last_status_us) <= d->timeout_us;
}

size_t kicker_driver_step(kicker_driver_t *d, time_us_t now_us, const uint8_t *rx, size_t rx_len,
                          const kicker_request_t *req, uint8_t tx[KLINK_COMMAND_BYTES])
{
    if (d->have_status && !kicker_driver_link_ok(d, now_us)) {
        d->have_status = false;
    }
    for (size_t i = 0; i < rx_len; ++i) {
        kicker_status_t s;
        if (klink_feed_status(&d->parser, rx[i], &s)) {
            d->status = s;
            d->have_status = true;
            d->last_status_us = now_us;
        }
    }
    const bool ok = kicker_driver_link_ok(d, now_us);
    if (d->was_ok && !ok) {
        ++d->link_losses;
    }
    d->was_ok = ok;

    if (req->new_kick && req->action != KLINK_ACTION_NONE) {
        d->kick_id = (uint8_t)(d->kick_id + 1u);
    }
    kicker_command_t c;
    memset(&c, 0, sizeof c);
    c.sequence = d->sequence;
    c.charge_enable = req->charge_enable;
    c.discharge = req->discharge;
    c.clear_faults = req->clear_faults;
    c.target_v = req->target_v;
    c.kick_id = d->kick_id;
    c.action = req->action;
    if (req->action != KLINK_ACTION_NONE) {
        c.on_breakbeam = req->on_breakbeam;
        c.force = req->force;
        c.pulse_us = req->pulse_us;
    }
    if (klink_encode_command(&c, tx) != KLINK_OK) {
        return 0u;
    }
    d->sequence = (uint8_t)(d->sequence + 1u);
    return KLINK_COMMAND_BYTES;
}
