/*
 * A recorded robot input trace: every main-board tick's robot_inputs_t of a
 * firmware-in-the-loop simulation run (tests/pil/robot/record_robot_trace.cpp), stored
 * compressed in flash and replayed tick by tick through robot_step (pil_robot_trace.c).
 *
 * Format (robot_trace_data.c, generated):
 *   - robot_trace_info: identity, robot_init time, tick count, what the recording run
 *     sent and what its outputs folded to (robot_trace_fold_outputs);
 *   - robot_trace_bytes: one adaptive binary range-coded stream (the LZMA coder: 11-bit
 *     probabilities, shift 5). Each tick is the flat vector of ROBOT_TRACE_FIELDS
 *     integers of robot_trace_flatten (time, per motor hall state/flags/counters/edge
 *     time/period, per wheel encoder count/errors, six ADC results, e-stop, watchdog,
 *     overruns, radio and kicker byte counts), each coded as the zigzag residual against
 *     a predictor from the previous ticks and the fields already decoded in this tick
 *     (robot_trace_predict), then the radio bytes and the kicker bytes, each coded as
 *     the difference to a prediction: the byte one frame length earlier in the same
 *     stream, or the frame's CRC (robot_trace_predict_byte).
 * Integer only: the same decoder runs natively and on rv32.
 */
#ifndef SKUBA_PIL_ROBOT_TRACE_H
#define SKUBA_PIL_ROBOT_TRACE_H

#include <stddef.h>
#include <stdint.h>

#include "app/robot.h"
#include "pil.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- The recorded trace (robot_trace_data.c) --------------------------------------- */

typedef struct {
    uint8_t team;
    uint8_t robot_id;
    uint32_t init_us;             /* robot_init time */
    uint32_t ticks;               /* ticks in the stream */
    uint32_t seed;                /* the simulation's world seed */
    uint32_t commands_sent;       /* valid command frames for this robot handed to the radio */
    uint32_t duplicates_sent;     /* of those, repeats of the previous frame (same sequence) */
    uint32_t kick_frames_sent;    /* command frames with a kick */
    uint32_t silence_start_us[2]; /* the two radio silences of the script */
    uint32_t silence_end_us[2];
    uint32_t recorded_output_digest; /* robot_trace_fold_outputs over the recording run */
} robot_trace_info_t;

extern const robot_trace_info_t robot_trace_info;
extern const uint8_t robot_trace_bytes[];
extern const size_t robot_trace_bytes_len;

/* ---- Flat per-tick vector ------------------------------------------------------------ */

#define ROBOT_TRACE_FIELDS (1u + 6u * HAL_MOTOR_COUNT + 2u * HAL_WHEEL_COUNT + HAL_ADC_CHANNELS + 5u)
#define ROBOT_TRACE_RADIO_PERIOD RADIO_COMMAND_BYTES /* byte predictor distance per stream */
#define ROBOT_TRACE_KICKER_PERIOD KLINK_STATUS_BYTES

/* robot_inputs_t <-> flat vector (the byte pointers are not part of it; the lengths are). */
void robot_trace_flatten(const robot_inputs_t *in, uint32_t v[ROBOT_TRACE_FIELDS]);
void robot_trace_unflatten(const uint32_t v[ROBOT_TRACE_FIELDS], robot_inputs_t *in);
/* Width in bits of field f (8, 16 or 32): values and residuals wrap at it. */
unsigned robot_trace_field_bits(unsigned f);
/* Prediction of field f from the previous ticks (hist[0] the last one, hist[3] four
 * ticks ago) and fields 0..f-1 of this tick. The sensors change at the 1 ms physics
 * steps, so increments repeat every 3 ticks (5 ms). */
#define ROBOT_TRACE_HISTORY 4u
uint32_t robot_trace_predict(unsigned f, const uint32_t hist[ROBOT_TRACE_HISTORY][ROBOT_TRACE_FIELDS],
                             const uint32_t cur[ROBOT_TRACE_FIELDS]);
/* Prediction of the byte at position pos (0..period-1) of a stream's current frame:
 * the byte one frame earlier (ring), or for the last two the CRC-16 of the frame's
 * first period-2 bytes (little-endian, as robot/frame.h), which ring already holds. */
uint8_t robot_trace_predict_byte(const uint8_t *ring, uint32_t period, uint32_t pos);

/* ---- Adaptive models shared by the encoder and the decoder --------------------------- */

#define ROBOT_TRACE_PROB_BITS 11u
#define ROBOT_TRACE_PROB_INIT (1u << (ROBOT_TRACE_PROB_BITS - 1u))

typedef struct {
    uint16_t zero[2];     /* residual zero; context: the previous residual was zero */
    uint16_t nbits[32];   /* bit tree over (bit length of the zigzag value) - 1 */
    uint16_t high[33][4]; /* the two bits below the leading one, per bit length */
    uint8_t last_zero;
} robot_trace_int_model_t;

typedef struct {
    robot_trace_int_model_t field[ROBOT_TRACE_FIELDS];
    uint16_t radio[ROBOT_TRACE_RADIO_PERIOD][256]; /* bit tree of the byte difference per position */
    uint16_t kicker[ROBOT_TRACE_KICKER_PERIOD][256];
    uint8_t radio_ring[ROBOT_TRACE_RADIO_PERIOD];
    uint8_t kicker_ring[ROBOT_TRACE_KICKER_PERIOD];
    uint32_t radio_pos, kicker_pos;
    uint32_t hist[ROBOT_TRACE_HISTORY][ROBOT_TRACE_FIELDS];
} robot_trace_model_t;

void robot_trace_model_init(robot_trace_model_t *m);

/* ---- Decoder ----------------------------------------------------------------------------- */

typedef struct {
    const uint8_t *p, *end;
    uint32_t range, code;
    robot_trace_model_t model;
    uint32_t ticks_left;
    uint8_t radio_rx[ROBOT_RADIO_RX_MAX];
    uint8_t kicker_rx[ROBOT_KICKER_RX_MAX];
} robot_trace_reader_t;

void robot_trace_reader_init(robot_trace_reader_t *r, const uint8_t *bytes, size_t len, uint32_t ticks);
/* Decodes the next tick into *in (its byte pointers point into the reader); false at the
 * end of the trace or for a malformed stream. */
bool robot_trace_next(robot_trace_reader_t *r, robot_inputs_t *in);

/* ---- What a tick's outputs fold to ------------------------------------------------------ */

static inline void robot_trace_fold_outputs(pil_digest_t *d, const robot_outputs_t *out)
{
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        pil_digest_u8(d, out->drive[m]);
        pil_digest_u32(d, out->duty_clocks[m]);
        pil_digest_u8(d, out->clear_hall_fault[m] ? 1u : 0u);
    }
    pil_digest_u8(d, (uint8_t)out->radio_tx_len);
    for (size_t i = 0; i < out->radio_tx_len && i < RADIO_PAYLOAD_BYTES; ++i) {
        pil_digest_u8(d, out->radio_tx[i]);
    }
    pil_digest_u8(d, (uint8_t)out->kicker_tx_len);
    for (size_t i = 0; i < out->kicker_tx_len && i < KLINK_COMMAND_BYTES; ++i) {
        pil_digest_u8(d, out->kicker_tx[i]);
    }
}

#ifdef __cplusplus
}
#endif

#endif
