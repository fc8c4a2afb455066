/*
 * Hall-versus-encoder consistency (wheel motors).
 *
 * EC45 flat: 8 pole pairs x 6 = 48 hall steps per turn, E4P: 1440 counts per turn, so
 * 30 counts per hall step. Each tick the signed hall steps (from the edge count and the
 * sector change, see commutation_direction) and the encoder counts are compared:
 *     e += counts - 30 * steps                 (counts, kept as Q8)
 * e is the drift between the two position sensors. Its offset from the unknown hall
 * alignment is below one step (30 counts); a lost hall edge adds one step. e leaks
 * toward zero with a time constant of `leak_shift` ticks (2^8 = 256 ticks = 0.43 s),
 * so an offset never grows into a fault, while a sensor that stops, counts backwards or
 * counts at a wrong rate keeps e above the tolerance. |e| above `tolerance_counts` for
 * `persist_ticks` consecutive ticks raises the fault (latched until cleared).
 * The signed steps of a tick are the net travel of its edges, not edges times one
 * direction: a wheel dithering across a hall edge (edges back and forth within a tick)
 * moves no step. The net travel is the value congruent to the sector change (mod 6) and
 * no larger than the edge count; where several fit (three or more edges in a tick) the
 * one closest to the encoder is taken. Ticks with an invalid hall, or whose sector change
 * no edge count explains (a skipped step, which the hall-sequence check counts), are
 * skipped.
 */
#ifndef SKUBA_FW_MOTOR_HALL_ENCODER_CHECK_H
#define SKUBA_FW_MOTOR_HALL_ENCODER_CHECK_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint16_t counts_per_step;  /* 30 */
    uint16_t tolerance_counts; /* 60: two hall steps */
    uint16_t persist_ticks;    /* 30: 50 ms */
    uint8_t leak_shift;        /* 8 */
} hall_encoder_check_config_t;

typedef struct {
    hall_encoder_check_config_t cfg;
    int32_t error_q8; /* counts, Q8 */
    uint16_t bad_ticks;
    uint16_t edges;
    uint8_t sector;
    bool primed;
    bool fault;
} hall_encoder_check_t;

/* Returns false on a bad config (the check then never faults). */
bool hall_encoder_check_init(hall_encoder_check_t *c, const hall_encoder_check_config_t *cfg);

/* One tick: latched hall state and edge count, encoder counts moved this tick.
 * Returns the (latched) fault. */
bool hall_encoder_check_step(hall_encoder_check_t *c, uint8_t hall, uint16_t edges, int32_t encoder_delta);

void hall_encoder_check_clear(hall_encoder_check_t *c);

#ifdef __cplusplus
}
#endif

#endif
