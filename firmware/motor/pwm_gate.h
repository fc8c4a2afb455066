/*
 * Complementary PWM with dead-time: the reference model of the FPGA's gate logic.
 *
 * Timing (HAL contract): a 30 MHz counter runs 0..1499 and wraps, an edge-aligned PWM
 * period of 1500 clocks = 50 us = 20 kHz, duty resolution 1 clock (1/1500 = 0.067 %).
 * Per phase the commutation gives a level (commutation.h); the wanted switch is
 *     PHASE_HIGH   high side while counter < duty, low side otherwise (synchronous
 *                  rectification: the off-time current flows through the low switch)
 *     PHASE_LOW    low side all the time
 *     PHASE_FLOAT  none
 * Dead-time stage, per phase and per clock: a switch that is no longer wanted turns off
 * at once; a wanted switch turns on only after both switches of the phase have been off
 * for at least `deadtime` consecutive clocks. So every turn-on edge, whatever caused
 * it (PWM edge, commutation step, direction reversal, enable), is preceded by
 * `deadtime` clocks with the phase's both switches off, and the two switches of a phase
 * are never on together. Pulses shorter than the dead-time are swallowed.
 *
 *   counter  0    T         D   D+T                1499|0    T
 *   PWM      ‾‾‾‾‾‾‾‾‾‾‾‾‾‾‾|_______________________|‾‾‾‾‾‾‾‾‾‾‾
 *   high     ____|‾‾‾‾‾‾‾‾‾‾|_______________________|____|‾‾‾‾‾
 *   low      ‾|__|__________|___|‾‾‾‾‾‾‾‾‾‾‾‾‾‾‾‾‾‾‾|_________
 *                 <- T ->        <- T ->             <- T ->
 *   (T = dead-time, D = duty; in steady state high is on [T, D), low on [D+T, 1500))
 *
 * Gate bit mask: bit 2p = high switch of phase p, bit 2p+1 = low switch (p = A, B, C).
 */
#ifndef SKUBA_FW_MOTOR_PWM_GATE_H
#define SKUBA_FW_MOTOR_PWM_GATE_H

#include <stdbool.h>
#include <stdint.h>

#include "motor/commutation.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PWM_PERIOD_CLOCKS 1500u         /* = HAL_PWM_PERIOD_CLOCKS */
#define PWM_DEADTIME_DEFAULT_CLOCKS 15u /* = HAL_DEADTIME_DEFAULT_CLOCKS, 500 ns */
#define PWM_DEADTIME_MAX_CLOCKS 255u    /* 8.5 us; larger values are clamped */

#define PWM_GATE_HIGH(p) ((uint8_t)(1u << (2u * (p))))
#define PWM_GATE_LOW(p) ((uint8_t)(2u << (2u * (p))))

typedef struct {
    uint8_t on;          /* 0 none, 1 high switch, 2 low switch */
    uint16_t off_clocks; /* consecutive clocks with both switches off (saturating) */
} pwm_phase_t;

typedef struct {
    pwm_phase_t phase[PHASE_COUNT];
} pwm_gate_t;

/* All switches off, dead-time already elapsed. */
void pwm_gate_init(pwm_gate_t *g);

/* One counter clock. duty_clocks above the period is taken as the period, a counter at
 * or above the period as counter % period, a dead-time above the maximum as the
 * maximum. Returns the six gate signals. */
uint8_t pwm_gate_step(pwm_gate_t *g, const commutation_t *c, uint16_t duty_clocks, uint16_t counter,
                      uint16_t deadtime_clocks);

/* Convenience: commutation lookup and one clock. */
uint8_t pwm_gate_step_hall(pwm_gate_t *g, uint8_t hall, motor_drive_t drive, uint16_t duty_clocks,
                           uint16_t counter, uint16_t deadtime_clocks);

/* Per-period averaged form for the simulator: the steady-state number of clocks per
 * period each switch is on for a fixed commutation step, duty and dead-time (exactly
 * what pwm_gate_step produces once the step has lasted a full period). The remaining
 * clocks of a driven phase are dead-time (both off: the current flows through a body
 * diode). */
typedef struct {
    uint8_t level[PHASE_COUNT]; /* phase_level_t */
    uint16_t high_on_clocks[PHASE_COUNT];
    uint16_t low_on_clocks[PHASE_COUNT];
} pwm_gate_average_t;
pwm_gate_average_t pwm_gate_average(const commutation_t *c, uint16_t duty_clocks, uint16_t deadtime_clocks);

#ifdef __cplusplus
}
#endif

#endif
