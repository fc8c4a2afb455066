/*
 * The serial link between the main board and the kicker board (docs/kicker.md has the
 * byte maps). Envelope of robot/frame.h: sync 0xC3 0x3C, version 1, CRC-16/CCITT-FALSE,
 * little-endian; 460800 baud 8N1.
 *
 *   command  main -> kicker, 14 bytes, sent every main-board tick (600 Hz)
 *   status   kicker -> main, 15 bytes, sent every kicker tick that follows a command
 *
 * Kicks are edge-triggered over a repeated stream: a command carries a kick id, and the
 * kicker fires at most once per new id (the id of the last kick it executed or refused
 * comes back in the status). Resending the same command never fires twice.
 *
 * Both ends detect link loss: the kicker board discharges when no valid command arrived
 * for its timeout (kicker/kicker.h), the main board reports KICKER_LINK when no valid
 * status arrived for its timeout (kicker_driver_t below).
 */
#ifndef SKUBA_FW_KICKER_LINK_H
#define SKUBA_FW_KICKER_LINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common/fixed.h"
#include "robot/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define KLINK_SYNC0 0xC3u
#define KLINK_SYNC1 0x3Cu
#define KLINK_VERSION 1u
#define KLINK_TYPE_COMMAND 0x11u
#define KLINK_TYPE_STATUS 0x12u
#define KLINK_COMMAND_BYTES 14u
#define KLINK_STATUS_BYTES 15u
#define KLINK_BAUD 460800u

#define KLINK_TARGET_MAX_V 250u   /* highest target voltage a command may ask for */
#define KLINK_PULSE_MAX_US 10000u /* longest pulse a command may ask for (10 ms) */
#define KLINK_CAP_MAX_DV 3000u    /* capacitor reading range in the status: 0..300.0 V */

typedef enum {
    KLINK_ACTION_NONE = 0,
    KLINK_ACTION_KICK = 1, /* straight kick solenoid */
    KLINK_ACTION_CHIP = 2  /* chip solenoid */
} klink_action_t;

/* Kicker board state, as reported (the state machine of kicker/kicker.h). */
typedef enum {
    KICKER_STATE_SAFE = 0,        /* charger off, holding */
    KICKER_STATE_CHARGING = 1,    /* charger on */
    KICKER_STATE_READY = 2,       /* at target (hysteresis), charger off */
    KICKER_STATE_KICKING = 3,     /* a pulse is running or settling, charger off */
    KICKER_STATE_DISCHARGING = 4, /* emptying the capacitor with short pulses */
    KICKER_STATE_FAULT = 5,       /* latched fault: charger off */
    KICKER_STATE_COUNT = 6
} kicker_state_t;

/* Kicker fault bits (status frame). Latched ones stay until a command's clear flag rises. */
enum {
    KICKER_FAULT_STALE_VOLTAGE = 1u << 0,     /* latched: the capacitor ADC stopped converting */
    KICKER_FAULT_OVERVOLTAGE = 1u << 1,       /* latched: capacitor above the overvoltage limit */
    KICKER_FAULT_CHARGE_TIMEOUT = 1u << 2,    /* latched: charging made too little progress */
    KICKER_FAULT_DISCHARGE_TIMEOUT = 1u << 3, /* latched: discharge did not reach the safe level */
    KICKER_FAULT_PULSE = 1u << 4,             /* latched: the pulse timer refused or did not end */
    KICKER_FAULT_LINK_LOST = 1u << 5,         /* live: no valid command within the timeout */
    KICKER_FAULT_KICK_REFUSED = 1u << 6,      /* event: last immediate kick refused (no ball, not forced) */
    KICKER_FAULT_WATCHDOG = 1u << 7,          /* live: the board restarted after a watchdog expiry */
    KICKER_FAULT_LATCHED = 0x1Fu,
    KICKER_FAULT_ALL = 0xFFu /* bits 8..15 reserved, zero */
};

/* Status flag bits. */
#define KLINK_STATUS_BALL 0x01u     /* debounced breakbeam: ball present */
#define KLINK_STATUS_CHARGING 0x02u /* charger enabled */
#define KLINK_STATUS_READY 0x04u    /* capacitor at target */
#define KLINK_STATUS_LINK_OK 0x08u  /* the kicker receives valid commands */
#define KLINK_STATUS_ARMED 0x10u    /* a breakbeam-triggered kick waits for the ball */

typedef struct {
    uint8_t sequence;   /* main board's running count */
    bool charge_enable; /* keep the capacitor at target_v */
    bool discharge;     /* empty the capacitor (wins over charge_enable) */
    bool force;         /* fire without the ball (bench only) */
    bool on_breakbeam;  /* trigger: false immediate, true when the ball enters the beam */
    bool clear_faults;  /* a rising edge clears the latched faults */
    uint8_t target_v;   /* 0..KLINK_TARGET_MAX_V */
    uint8_t action;     /* klink_action_t */
    uint8_t kick_id;    /* a new id with an action requests one pulse */
    uint16_t pulse_us;  /* 0..KLINK_PULSE_MAX_US; the kicker caps it further */
} kicker_command_t;

typedef struct {
    uint8_t ack_sequence; /* sequence of the last command accepted */
    uint8_t state;        /* kicker_state_t */
    uint8_t flags;        /* KLINK_STATUS_* */
    uint16_t cap_dv;      /* capacitor voltage, 0.1 V units, 0..KLINK_CAP_MAX_DV */
    uint16_t faults;      /* KICKER_FAULT_* */
    uint8_t last_kick_id; /* id of the last kick executed or refused */
} kicker_status_t;

typedef enum { KLINK_OK = 0, KLINK_BAD_FRAME = 1, KLINK_BAD_FIELD = 2 } klink_result_t;

extern const frame_format_t klink_command_format;
extern const frame_format_t klink_status_format;

klink_result_t klink_encode_command(const kicker_command_t *c, uint8_t out[KLINK_COMMAND_BYTES]);
klink_result_t klink_decode_command(const uint8_t *frame, size_t len, kicker_command_t *out);
klink_result_t klink_encode_status(const kicker_status_t *s, uint8_t out[KLINK_STATUS_BYTES]);
klink_result_t klink_decode_status(const uint8_t *frame, size_t len, kicker_status_t *out);

/* Pulse width for a radio kick power 0..255 (linear, 255 = max_pulse_us). */
uint16_t klink_pulse_from_power(uint8_t power, uint16_t max_pulse_us);

/* ---- Byte-fed parser ---------------------------------------------------------------- */

typedef enum {
    KLINK_ROLE_KICKER = 0, /* the kicker board: parses commands */
    KLINK_ROLE_MAIN = 1    /* the main board: parses status */
} klink_role_t;

typedef struct {
    frame_counters_t frame;
    uint32_t bad_field;
    uint32_t accepted;
} klink_counters_t;

typedef struct {
    frame_parser_t framer;
    uint8_t role;
    uint32_t bad_field;
    uint32_t accepted;
} klink_parser_t;

void klink_parser_init(klink_parser_t *p, klink_role_t role);
/* True when the byte completed a valid frame of the parser's role; *out written only then. */
bool klink_feed_command(klink_parser_t *p, uint8_t byte, kicker_command_t *out);
bool klink_feed_status(klink_parser_t *p, uint8_t byte, kicker_status_t *out);
void klink_parser_counters(const klink_parser_t *p, klink_counters_t *out);

/* ---- Kicker-board receiver: parser + link-loss detection ---------------------------- */

#define KLINK_TIMEOUT_DEFAULT_US 50000u /* 30 missed commands at 600 Hz */

typedef struct {
    klink_parser_t parser;
    kicker_command_t last; /* latest accepted command */
    bool have_command;
    time_us_t last_rx_us;
    uint32_t timeout_us;
} klink_rx_t;

void klink_rx_init(klink_rx_t *rx, uint32_t timeout_us); /* 0: default */
unsigned klink_rx_feed(klink_rx_t *rx, const uint8_t *bytes, size_t n, time_us_t now_us);
bool klink_rx_ok(const klink_rx_t *rx, time_us_t now_us);
/* Drops the command once the timeout has passed (klink_rx_feed does it too); call once
 * per tick so that no counter wrap makes an old command valid again. */
void klink_rx_expire(klink_rx_t *rx, time_us_t now_us);

/* ---- Main-board driver, stepped once per robot tick -------------------------------- */

/* What the robot loop wants from the kicker this tick. */
typedef struct {
    bool charge_enable;
    uint8_t target_v;
    bool discharge;
    bool clear_faults;
    uint8_t action; /* klink_action_t of the current kick request; NONE cancels it */
    bool on_breakbeam;
    bool force;
    uint16_t pulse_us;
    bool new_kick; /* true on the tick a new kick is requested: a new kick id */
} kicker_request_t;

typedef struct {
    uint32_t timeout_us; /* no valid status for this long: link lost; 0 = default */
} kicker_driver_config_t;

typedef struct {
    klink_parser_t parser;
    kicker_status_t status; /* latest valid status */
    bool have_status;
    time_us_t last_status_us;
    uint32_t timeout_us;
    uint8_t sequence;     /* of the next command */
    uint8_t kick_id;      /* id of the current kick request */
    uint32_t link_losses; /* transitions from ok to lost */
    bool was_ok;
} kicker_driver_t;

void kicker_driver_init(kicker_driver_t *d, const kicker_driver_config_t *config);

/* One tick: parses the bytes received from the kicker, then writes this tick's command
 * frame into tx and returns its length (KLINK_COMMAND_BYTES), or 0 when the request is
 * invalid (nothing to send; the kicker then times out and discharges). */
size_t kicker_driver_step(kicker_driver_t *d, time_us_t now_us, const uint8_t *rx, size_t rx_len,
                          const kicker_request_t *req, uint8_t tx[KLINK_COMMAND_BYTES]);

/* True when a valid status arrived within the timeout. */
bool kicker_driver_link_ok(const kicker_driver_t *d, time_us_t now_us);

#ifdef __cplusplus
}
#endif

#endif
