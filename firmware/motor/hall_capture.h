/*
 * Hall input capture: the reference model of the FPGA's hall front end.
 *
 * Sampled at a fixed rate chosen by the caller (the FPGA samples every 30 clocks, i.e.
 * 1 MHz). A new hall value is accepted only after `filter_samples` equal consecutive
 * samples (glitch filter: 3 samples = 3 us rejects switching spikes, while the fastest
 * hall step, EC16 at 13000 rpm, lasts 770 us). For each accepted change:
 *   - 000 / 111: the invalid flag latches (the commutation floats every phase);
 *   - a step to a neighbouring sector: a valid edge, counted, with its time and the
 *     time since the previous valid edge;
 *   - any other change (a skipped step): counted as a bad transition.
 * The output fields are those of the HAL's hal_hall_t.
 */
#ifndef SKUBA_FW_MOTOR_HALL_CAPTURE_H
#define SKUBA_FW_MOTOR_HALL_CAPTURE_H

#include <stdbool.h>
#include <stdint.h>

#include "common/fixed.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HALL_CAPTURE_FILTER_DEFAULT 3u

/* Same fields and meaning as hal_hall_t. */
typedef struct {
    uint8_t hall;             /* filtered state, bit0 = H1 */
    bool invalid_hall;        /* 000/111 seen since the last clear */
    uint16_t bad_transitions; /* wrapping */
    uint16_t edges;           /* wrapping count of valid edges */
    uint32_t last_edge_us;
    uint32_t edge_period_us; /* 0 before two valid edges */
} hall_capture_out_t;

typedef struct {
    hall_capture_out_t out;
    uint8_t filter_samples; /* 1..255 */
    uint8_t candidate;
    uint8_t candidate_count;
    uint8_t last_valid_sector; /* HALL_SECTOR_INVALID until the first valid state */
    bool edge_seen;
} hall_capture_t;

/* filter_samples: 0 is taken as 1. `hall` is the initial (already stable) state. */
void hall_capture_init(hall_capture_t *hc, uint8_t filter_samples, uint8_t hall);

/* One sample of the raw hall lines (values above 7 count as invalid, 000). Returns true
 * when the filtered state changed at this sample. */
bool hall_capture_step(hall_capture_t *hc, uint8_t raw_hall, time_us_t now_us);

void hall_capture_clear_fault(hall_capture_t *hc);

#ifdef __cplusplus
}
#endif

#endif
