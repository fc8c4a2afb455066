/*
 * Radio protocol between the host AI and one robot (docs/radio_protocol.md has the byte
 * and bit maps). One codec for both ends: the firmware and the C++ host call the same
 * encode and decode functions (extern "C"), so there is no second encoder to drift.
 *
 * Frames (little-endian, envelope of robot/frame.h, sync 0xA5 0x5A, version 2):
 *   command    host -> robot, 22 bytes, one frame per robot, addressed by team and id
 *   feedback   robot -> host, 29 bytes
 *   telemetry  robot -> host, 32 bytes: latched faults and link counters
 * Each fits one 32-byte payload of a 2011-class 2.4 GHz radio (nRF24L01 class).
 *
 * Robot frame: x forward, y to the left, omega counter-clockwise positive (seen from
 * above). Units are in the field names: mm/s, mrad/s, crad/s (0.01 rad/s), rpm, mV, V.
 *
 * Every decoder validates every field: an out-of-range value, a reserved bit set, or a
 * field that the mode does not use but is not zero rejects the whole frame. Encoders
 * refuse the same frames, so an accepted frame re-encodes to exactly its bytes.
 */
#ifndef SKUBA_FW_RADIO_H
#define SKUBA_FW_RADIO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common/fixed.h"
#include "robot/frame.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RADIO_SYNC0 0xA5u
#define RADIO_SYNC1 0x5Au
#define RADIO_VERSION 2u /* 2: clear-faults bit, telemetry frame */
#define RADIO_TYPE_COMMAND 0x01u
#define RADIO_TYPE_FEEDBACK 0x02u
#define RADIO_TYPE_TELEMETRY 0x03u
#define RADIO_COMMAND_BYTES 22u
#define RADIO_FEEDBACK_BYTES 29u
#define RADIO_TELEMETRY_BYTES 32u
#define RADIO_PAYLOAD_BYTES 32u /* one radio payload; every frame fits */
#define RADIO_TELEMETRY_MOTORS 5u
#define RADIO_MOTOR_FAULT_ALL 0x03FFu /* MOTOR_FAULT_* bits a telemetry frame may carry */

#define RADIO_TEAM_BLUE 0u
#define RADIO_TEAM_YELLOW 1u
#define RADIO_ROBOT_ID_MAX 15u
#define RADIO_WHEELS 4u

/* Field ranges (inclusive, symmetric). */
#define RADIO_VXY_MAX_MM_S 5000      /* body velocity x and y: +-5 m/s */
#define RADIO_OMEGA_MAX_MRAD_S 30000 /* body angular velocity: +-30 rad/s */
#define RADIO_WHEEL_MAX_CRAD_S 30000 /* wheel angular velocity: +-300 rad/s */
#define RADIO_DUTY_MAX_Q15 32767     /* direct duty: -100 % .. +100 % */
#define RADIO_DRIBBLER_MAX_RPM 15000 /* dribbler speed, + pulls the ball in */
#define RADIO_BATTERY_MAX_MV 20475   /* the main board's battery ADC full scale */
#define RADIO_CAPACITOR_MAX_V 250u   /* kicker capacitor */

typedef enum {
    RADIO_MODE_STOP = 0,  /* every motor off; all four values zero */
    RADIO_MODE_BODY = 1,  /* value[0..2] = vx mm/s, vy mm/s, omega mrad/s; value[3] = 0 */
    RADIO_MODE_WHEEL = 2, /* value[i] = wheel i speed in crad/s (calibration) */
    RADIO_MODE_DUTY = 3   /* value[i] = wheel i PWM duty in Q15 (bench tests) */
} radio_mode_t;

typedef enum {
    RADIO_KICK_NONE = 0,
    RADIO_KICK_STRAIGHT = 1, /* flat kick */
    RADIO_KICK_CHIP = 2      /* chip kick */
} radio_kick_device_t;

typedef enum {
    RADIO_TRIGGER_IMMEDIATE = 0, /* fire now (if the ball is in the beam, unless forced) */
    RADIO_TRIGGER_BREAKBEAM = 1  /* stay armed, fire when the ball enters the beam */
} radio_kick_trigger_t;

/* Fault bits of the feedback frame (and of robot_feedback_t.fault_flags). */
enum {
    RADIO_FAULT_COMMAND_TIMEOUT = 1u << 0, /* no valid command within the timeout: stopped */
    RADIO_FAULT_BATTERY_LOW = 1u << 1,     /* battery below its limit */
    RADIO_FAULT_OVERCURRENT = 1u << 2,     /* a motor's current limit tripped */
    RADIO_FAULT_HALL = 1u << 3,            /* invalid hall state or impossible transition */
    RADIO_FAULT_ENCODER = 1u << 4,         /* quadrature errors or hall/encoder mismatch */
    RADIO_FAULT_WHEEL_STALL = 1u << 5,     /* a wheel does not follow its command */
    RADIO_FAULT_TICK_OVERRUN = 1u << 6,    /* the 600 Hz loop missed a period */
    RADIO_FAULT_WATCHDOG = 1u << 7,        /* the FPGA watchdog expired (gates off) */
    RADIO_FAULT_KICKER_LINK = 1u << 8,     /* no valid status from the kicker board */
    RADIO_FAULT_KICKER = 1u << 9,          /* the kicker board reports a fault */
    RADIO_FAULT_DRIBBLER = 1u << 10,       /* dribbler fault (hall, stall, current) */
    RADIO_FAULT_ALL = (1u << 11) - 1u      /* bits 11..15 are reserved and must be 0 */
};

/* Feedback status bits. */
#define RADIO_STATUS_BALL 0x01u         /* the breakbeam sees the ball */
#define RADIO_STATUS_KICKER_READY 0x02u /* capacitor charged to its target */
#define RADIO_STATUS_KICKER_CHARGING 0x04u

/* A command, decoded. Fields that the mode does not use are zero. */
typedef struct {
    uint8_t team;     /* RADIO_TEAM_BLUE / RADIO_TEAM_YELLOW */
    uint8_t robot_id; /* 0..15 */
    uint8_t sequence; /* host's running count, wraps at 256 */
    uint8_t mode;     /* radio_mode_t */
    int16_t vx_mm_s;  /* RADIO_MODE_BODY */
    int16_t vy_mm_s;
    int16_t omega_mrad_s;
    int16_t wheel_crad_s[RADIO_WHEELS]; /* RADIO_MODE_WHEEL; + pushes along (-sin a, cos a) */
    int16_t duty_q15[RADIO_WHEELS];     /* RADIO_MODE_DUTY */
    int16_t dribbler_rpm;               /* -15000 .. 15000 */
    uint8_t kick_device;                /* radio_kick_device_t */
    uint8_t kick_trigger;               /* radio_kick_trigger_t; 0 without a kick */
    bool kick_force;                    /* fire without the ball (bench only); false without a kick */
    uint8_t kick_power;                 /* 0..255 = 0..100 % of the maximum pulse; 0 without a kick */
    bool charge_enable;                 /* keep the kicker capacitor charged */
    bool discharge;                     /* empty the capacitor */
    bool clear_faults;                  /* clear latched faults whose cause is gone */
} radio_command_t;

/* A feedback frame, decoded. */
typedef struct {
    uint8_t team;
    uint8_t robot_id;
    uint8_t ack_sequence;               /* sequence of the last accepted command */
    int16_t wheel_crad_s[RADIO_WHEELS]; /* measured, +-RADIO_WHEEL_MAX_CRAD_S */
    int16_t vx_mm_s;                    /* measured body velocity, robot frame */
    int16_t vy_mm_s;
    int16_t omega_mrad_s;
    uint16_t battery_mv;  /* 0 .. RADIO_BATTERY_MAX_MV */
    uint8_t capacitor_v;  /* 0 .. RADIO_CAPACITOR_MAX_V */
    uint8_t status;       /* RADIO_STATUS_* */
    uint16_t fault_flags; /* RADIO_FAULT_* */
} radio_feedback_t;

/* A telemetry frame, decoded. Counters are the low bits of the robot's wrapping counts:
 * the host takes differences between frames. */
typedef struct {
    uint8_t team;
    uint8_t robot_id;
    uint16_t motor_faults[RADIO_TELEMETRY_MOTORS]; /* latched MOTOR_FAULT_* per motor (4 = dribbler) */
    uint8_t kicker_faults;                         /* KICKER_FAULT_* of the latest kicker status */
    uint16_t radio_rejected;                       /* radio frames rejected: envelope, CRC or field */
    uint16_t radio_bytes_lost;                     /* radio bytes the UART dropped (receive FIFO overrun) */
    uint16_t radio_timeouts;                       /* command timeouts: RUNNING -> BRAKING */
    uint16_t kicker_rejected;                      /* kicker-link frames rejected */
    uint16_t kicker_bytes_lost;
    uint8_t kicker_link_losses; /* kicker link ok -> lost */
    uint8_t tick_overruns;
    uint8_t radio_repeated; /* valid commands repeating the previous sequence */
} radio_telemetry_t;

typedef enum {
    RADIO_OK = 0,
    RADIO_BAD_FRAME = 1, /* envelope: length, sync, version, type or CRC */
    RADIO_BAD_FIELD = 2  /* a field out of range, a reserved bit set */
} radio_result_t;

/* The envelopes (constant tables); the uplink format accepts feedback and telemetry. */
extern const frame_format_t radio_command_format;
extern const frame_format_t radio_feedback_format;
extern const frame_format_t radio_telemetry_format;
extern const frame_format_t radio_uplink_format;

/* Encoders: write exactly RADIO_COMMAND_BYTES / RADIO_FEEDBACK_BYTES into `out` and return
 * RADIO_OK, or write nothing and return RADIO_BAD_FIELD for an invalid struct. */
radio_result_t radio_encode_command(const radio_command_t *cmd, uint8_t out[RADIO_COMMAND_BYTES]);
radio_result_t radio_encode_feedback(const radio_feedback_t *fb, uint8_t out[RADIO_FEEDBACK_BYTES]);

/* Decoders of one whole frame in memory (e.g. an LCM radio_frame_t payload). `out` is
 * written only on RADIO_OK. No address filter: the caller compares team and id. */
radio_result_t radio_decode_command(const uint8_t *frame, size_t len, radio_command_t *out);
radio_result_t radio_decode_feedback(const uint8_t *frame, size_t len, radio_feedback_t *out);

radio_result_t radio_encode_telemetry(const radio_telemetry_t *t, uint8_t out[RADIO_TELEMETRY_BYTES]);
radio_result_t radio_decode_telemetry(const uint8_t *frame, size_t len, radio_telemetry_t *out);

/* Clamps measured values into the feedback ranges (so the robot never sends a frame
 * that its host would reject). */
void radio_feedback_clamp(radio_feedback_t *fb);

/* The safe command the robot runs without a valid one: stop, dribbler off, no kick,
 * charging off. */
void radio_command_stop(radio_command_t *out, uint8_t team, uint8_t robot_id);

/* ---- Byte-fed parser -------------------------------------------------------------- */

typedef enum {
    RADIO_ROLE_ROBOT = 0, /* accepts commands addressed to (team, robot_id) */
    RADIO_ROLE_HOST = 1   /* accepts feedback from any robot of `team` */
} radio_role_t;

typedef struct {
    frame_counters_t frame; /* envelope: skipped bytes, bad length/version/type/CRC */
    uint32_t bad_field;     /* envelope fine, a field out of range */
    uint32_t other_robot;   /* valid frame for another robot or team: ignored */
    uint32_t accepted;
    uint32_t telemetry; /* host role: telemetry frames seen (not decoded by the parser) */
} radio_counters_t;

typedef struct {
    frame_parser_t framer;
    uint8_t role; /* radio_role_t */
    uint8_t team;
    uint8_t robot_id;
    uint32_t bad_field;
    uint32_t other_robot;
    uint32_t accepted;
    uint32_t telemetry;
} radio_parser_t;

/* Returns false for an invalid team or robot id (the parser then accepts nothing). */
bool radio_parser_init(radio_parser_t *p, radio_role_t role, uint8_t team, uint8_t robot_id);

/* Robot role: feeds one byte; true when it completed a command for this robot, which is
 * then in *out. `out` is not touched otherwise. */
bool radio_parser_feed_command(radio_parser_t *p, uint8_t byte, radio_command_t *out);

/* Host role: the same for feedback frames of the parser's team. A telemetry frame is
 * counted in `telemetry` and returns false; its bytes are then p->framer.buf[0 ..
 * p->framer.frame_len-1] until the next call (radio_decode_telemetry decodes them). */
bool radio_parser_feed_feedback(radio_parser_t *p, uint8_t byte, radio_feedback_t *out);

void radio_parser_counters(const radio_parser_t *p, radio_counters_t *out);

/* ---- Robot-side receiver: parser + command timeout, stepped once per tick -------------- */

#define RADIO_TIMEOUT_DEFAULT_US 100000u /* 100 ms without a command: stop */

typedef struct {
    uint8_t team;
    uint8_t robot_id;
    uint32_t timeout_us; /* 0 selects RADIO_TIMEOUT_DEFAULT_US */
} radio_rx_config_t;

typedef struct {
    radio_parser_t parser;
    radio_command_t last; /* latest new command */
    bool have_command;    /* `last` is valid and has not timed out */
    bool have_sequence;   /* `last.sequence` holds the sequence of a command once received */
    time_us_t last_rx_us; /* when `last` was accepted */
    uint32_t timeout_us;
    uint32_t repeated; /* valid frames for this robot with the previous command's sequence */
} radio_rx_t;

bool radio_rx_init(radio_rx_t *rx, const radio_rx_config_t *config);

/* Feeds the bytes the radio delivered this tick; returns how many new commands for this
 * robot they completed (the newest wins). A valid frame whose sequence equals the latest
 * command's is a repeat: it is counted in `repeated` and neither replaces the command nor
 * restarts the timeout, so a base station stuck on one frame stops the robot after the
 * timeout like silence does. Also expires the command (radio_rx_expire). */
unsigned radio_rx_feed(radio_rx_t *rx, const uint8_t *bytes, size_t n, time_us_t now_us);

/* Drops the command once the timeout has passed. Call at least once per timeout
 * (radio_rx_feed does): afterwards no counter wrap can make the old command active. */
void radio_rx_expire(radio_rx_t *rx, time_us_t now_us);

/* True when a command arrived within the timeout before `now_us`. */
bool radio_rx_active(const radio_rx_t *rx, time_us_t now_us);

/* The command to run now: the latest one, or radio_command_stop() after the timeout. */
void radio_rx_command(const radio_rx_t *rx, time_us_t now_us, radio_command_t *out);

#ifdef __cplusplus
}
#endif

#endif
