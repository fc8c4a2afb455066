/*
 * Speed from hall edge timing (the dribbler, EC16: 1 pole pair, 6 edges per turn).
 *
 * Counting edges per 600 Hz tick is useless here: one edge per tick is already
 * 6000 rpm. The FPGA time-stamps every valid hall edge; the speed magnitude is
 *     |w| = (2*pi / (6 * pole_pairs)) / T     [rad/s],
 * where T is the latest edge period, or the time since the latest edge if that is
 * longer already (the motor is slowing down: the estimate decays instead of holding).
 * No edge within `stall_timeout_us`: the speed is 0 (stalled). The direction comes from
 * the hall sector change across the edges counted since the previous tick
 * (commutation_direction); when that is ambiguous the previous direction is kept.
 *
 * Resolution: at 13000 rpm T = 769 us, a 1 us step changes the estimate by 0.13 %.
 */
#ifndef SKUBA_FW_MOTOR_HALL_SPEED_H
#define SKUBA_FW_MOTOR_HALL_SPEED_H

#include <stdbool.h>
#include <stdint.h>

#include "common/fixed.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HALL_SPEED_STALL_TIMEOUT_DEFAULT_US 20000u /* below 500 rpm (EC16) reads as 0 */
#define HALL_SPEED_MIN_PERIOD_US 20u               /* shorter periods are implausible */

typedef struct {
    uint8_t pole_pairs;        /* 1..32 */
    uint32_t stall_timeout_us; /* > 0 */
} hall_speed_config_t;

typedef struct {
    uint32_t k_rad_s_q8_us; /* (2*pi/(6*pole_pairs)) * 1e6 * 2^8 */
    uint32_t stall_timeout_us;
    uint16_t edges;
    uint8_t sector;
    int8_t sign;
    bool stalled;
    bool primed;
} hall_speed_t;

/* Returns false (and configures 1 pole pair, default timeout) on a bad config. */
bool hall_speed_init(hall_speed_t *hs, const hall_speed_config_t *cfg);

/* One tick with the latched hall capture. Returns the signed speed in rad/s, Q16. */
int32_t hall_speed_step(hall_speed_t *hs, uint8_t hall, uint16_t edges, uint32_t last_edge_us,
                        uint32_t edge_period_us, time_us_t now_us);

#ifdef __cplusplus
}
#endif

#endif
