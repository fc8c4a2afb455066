/*
 * Six-step commutation: the reference model of the FPGA's commutation table.
 *
 * Hall convention (bit0 = H1, bit1 = H2, bit2 = H3, as in the HAL). The electrical
 * revolution is split into six 60-degree sectors; sector k spans electrical angles
 * [30 + 60k, 90 + 60k) degrees, phase A's back-EMF peaking at 90 degrees. With positive
 * rotation (positive speed, encoder counting up) the hall state walks
 *     sector   0    1    2    3    4    5
 *     hall    101  001  011  010  110  100     (H3 H2 H1; decimal 5 1 3 2 6 4)
 * 000 and 111 are impossible with 120-degree hall spacing: they float every phase.
 *
 * Forward drive (positive torque) connects the phase with the most positive back-EMF
 * high (PWM) and the most negative one low; reverse swaps high and low:
 *     sector    0    1    2    3    4    5
 *     forward  A+B- A+C- B+C- B+A- C+A- C+B-
 *     reverse  B+A- C+A- C+B- A+B- A+C- B+C-
 * (x+ = driven high with PWM, y- = low side on, the third phase floats.)
 */
#ifndef SKUBA_FW_MOTOR_COMMUTATION_H
#define SKUBA_FW_MOTOR_COMMUTATION_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Drive command; the values equal hal_drive_t's (0 off, 1 forward, 2 reverse). */
typedef enum { MOTOR_DRIVE_OFF = 0, MOTOR_DRIVE_FORWARD = 1, MOTOR_DRIVE_REVERSE = 2 } motor_drive_t;

#define HALL_SECTOR_INVALID 0xFFu
#define HALL_SECTORS 6u

enum { PHASE_A = 0, PHASE_B = 1, PHASE_C = 2, PHASE_COUNT = 3, PHASE_NONE = 3 };

/* What a phase's half bridge does during the commutation step. */
typedef enum {
    PHASE_FLOAT = 0, /* both switches off */
    PHASE_HIGH = 1,  /* complementary PWM: high side during duty, low side otherwise */
    PHASE_LOW = 2    /* low side on for the whole step */
} phase_level_t;

typedef struct {
    uint8_t level[PHASE_COUNT]; /* phase_level_t per phase A, B, C */
    uint8_t high_phase;         /* PHASE_A..C, or PHASE_NONE */
    uint8_t low_phase;
    uint8_t float_phase; /* PHASE_NONE in all three when !valid */
    bool valid;          /* false: invalid hall, drive off or bad input: no phase driven */
} commutation_t;

/* Sector 0..5 of a hall state, HALL_SECTOR_INVALID for 000, 111 or a value above 7.
 * Inline: it sits on the 600 Hz path of every motor. */
static inline uint8_t commutation_sector(uint8_t hall)
{
    /* hall 0..7 -> sector; 0xFF marks 000 and 111 */
    static const uint8_t sector_of_hall[8] = {HALL_SECTOR_INVALID, 1u, 3u, 2u, 5u, 0u, 4u,
                                              HALL_SECTOR_INVALID};
    return hall < 8u ? sector_of_hall[hall] : (uint8_t)HALL_SECTOR_INVALID;
}

/* Hall state of a sector (0..5); 0 (invalid) for other values. For plants and tests. */
uint8_t commutation_hall_of_sector(uint8_t sector);

/* The phase assignment for a hall state and drive. Invalid hall or MOTOR_DRIVE_OFF (or
 * a drive value outside the enum): every phase floats and valid is false. */
commutation_t commutation_lookup(uint8_t hall, motor_drive_t drive);

/* Direction of travel between two sectors given the number of valid hall edges seen in
 * between (wrapping 16-bit count): +1 or -1 when the step count and the sector change
 * agree in exactly one direction, 0 when ambiguous (edges = 0 or 3 mod 6) or when a
 * sector is invalid. */
int32_t commutation_direction(uint8_t sector_before, uint8_t sector_now, uint16_t edges);

#ifdef __cplusplus
}
#endif

#endif
