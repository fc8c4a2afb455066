/*
 * Motor supervisor: enable, fault latch and clear, safe-off.
 *
 *   state \ event   FAULT    CLEAR      ENABLE    DISABLE   (none)
 *   DISABLED        FAULT    DISABLED   ENABLED   DISABLED  DISABLED
 *   ENABLED         FAULT    ENABLED    ENABLED   DISABLED  ENABLED
 *   FAULT           FAULT    DISABLED   FAULT     FAULT     FAULT
 *
 * Events are evaluated once per tick in priority order FAULT > CLEAR > DISABLE >
 * ENABLE. FAULT: any active fault bit. CLEAR: a clear request while no fault is active
 * (the latched bits are then dropped). From FAULT the motor always passes through
 * DISABLED: a clear never re-enables by itself. Only ENABLED lets the drive on; every
 * other state means safe-off (drive OFF, all gates off).
 */
#ifndef SKUBA_FW_MOTOR_MOTOR_SUPERVISOR_H
#define SKUBA_FW_MOTOR_MOTOR_SUPERVISOR_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Fault bits (shared by every motor module and the channel output). */
#define MOTOR_FAULT_HALL_INVALID (1u << 0)  /* 000 or 111 seen */
#define MOTOR_FAULT_HALL_SEQUENCE (1u << 1) /* too many skipped hall steps */
#define MOTOR_FAULT_ENCODER (1u << 2)       /* too many illegal quadrature transitions */
#define MOTOR_FAULT_HALL_ENCODER (1u << 3)  /* hall and encoder disagree */
#define MOTOR_FAULT_OVERCURRENT (1u << 4)   /* current above the hard limit */
#define MOTOR_FAULT_BATTERY (1u << 5)       /* supply outside its range */
#define MOTOR_FAULT_INPUT (1u << 6)         /* a sensor value out of its range */
#define MOTOR_FAULT_CONFIG (1u << 7)        /* the channel configuration was rejected */
#define MOTOR_FAULT_STALL (1u << 8)         /* speed loop saturated, the wheel does not turn */
#define MOTOR_FAULT_I2T (1u << 9)           /* the winding's i2t (thermal) limit was exceeded */
#define MOTOR_FAULT_ALL 0x03FFu

typedef enum {
    MOTOR_SUP_DISABLED = 0,
    MOTOR_SUP_ENABLED = 1,
    MOTOR_SUP_FAULT = 2,
    MOTOR_SUP_STATES = 3
} motor_sup_state_t;

typedef enum {
    MOTOR_SUP_EV_NONE = 0,
    MOTOR_SUP_EV_FAULT = 1,
    MOTOR_SUP_EV_CLEAR = 2,
    MOTOR_SUP_EV_DISABLE = 3,
    MOTOR_SUP_EV_ENABLE = 4,
    MOTOR_SUP_EVENTS = 5
} motor_sup_event_t;

typedef struct {
    uint8_t state;    /* motor_sup_state_t */
    uint16_t latched; /* fault bits seen since the last successful clear */
} motor_supervisor_t;

void motor_supervisor_init(motor_supervisor_t *s);

/* The transition table itself (for tests that walk it). Out-of-range: FAULT. */
motor_sup_state_t motor_supervisor_next(motor_sup_state_t state, motor_sup_event_t ev);

/* One tick. `active_faults`: fault bits present now. Returns true when the drive may be
 * on (state ENABLED after the step). */
bool motor_supervisor_step(motor_supervisor_t *s, bool enable, bool clear, uint16_t active_faults);

#ifdef __cplusplus
}
#endif

#endif
