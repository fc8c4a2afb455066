/*
 * The simulator side of the HAL: one robot's FPGA cores as a plain struct.
 *
 * The simulator (the "plant") writes sensor values into the live fields and moves
 * bytes through the byte queues; the firmware sees them through skuba/hal.h exactly as
 * on the robot: sensors only change when the firmware latches them, the control tick
 * is a pending flag, the watchdog forces the gates off when it is not kicked in time.
 * Nothing here is global: each simulated robot owns one struct skuba_hal.
 */
#ifndef SKUBA_HAL_SIM_H
#define SKUBA_HAL_SIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "skuba/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HAL_SIM_QUEUE_BYTES 256u

/* A byte FIFO standing in for a UART's receive or transmit buffer. */
typedef struct {
    uint8_t data[HAL_SIM_QUEUE_BYTES];
    uint16_t head;     /* next byte to pop */
    uint16_t count;    /* bytes queued */
    uint32_t overruns; /* bytes dropped because the queue was full */
} hal_sim_queue_t;

/* What the sensors read now (written by the plant) and what the firmware latched. */
typedef struct {
    hal_hall_t hall[HAL_MOTOR_COUNT];
    hal_encoder_t encoder[HAL_WHEEL_COUNT];
    uint16_t adc[HAL_ADC_CHANNELS];
} hal_sim_inputs_t;

/* What the power stage applies (read by the plant): the motor outputs the firmware wrote
 * in the previous control period, committed by hal_sim_tick. */
typedef struct {
    hal_drive_t drive[HAL_MOTOR_COUNT];
    uint16_t duty_clocks[HAL_MOTOR_COUNT];
    uint16_t deadtime_clocks;
    bool hall_fault_clear[HAL_MOTOR_COUNT]; /* FAULT_CLEAR written; the plant's FPGA model consumes it */
} hal_sim_outputs_t;

struct skuba_hal {
    uint32_t time_us;
    bool tick_pending;
    uint32_t tick_overruns;

    uint32_t watchdog_timeout_us; /* 0 disables */
    uint32_t watchdog_last_kick_us;
    bool watchdog_expired; /* latched: gates stay off until hal_sim_init */

    hal_identity_t identity;
    bool estop;                                   /* the e-stop switch */
    hal_sim_inputs_t live;                        /* plant -> sensors */
    hal_sim_inputs_t latched;                     /* sensors -> firmware at hal_inputs_latch */
    hal_sim_outputs_t out;                        /* power stage: committed at each tick */
    hal_drive_t shadow_drive[HAL_MOTOR_COUNT];    /* written by hal_motor_write ... */
    uint16_t shadow_duty_clocks[HAL_MOTOR_COUNT]; /* ... applied at the next hal_sim_tick */

    hal_sim_queue_t radio_rx;  /* plant -> firmware */
    hal_sim_queue_t radio_tx;  /* firmware -> plant */
    hal_sim_queue_t kicker_rx; /* kicker board -> main board */
    hal_sim_queue_t kicker_tx; /* main board -> kicker board */
};

/* Powers up one robot's FPGA: every motor off, queues empty, watchdog armed with
 * `watchdog_timeout_us` from `time_us`, identity as set by the DIP switches. */
void hal_sim_init(skuba_hal_t *hal, hal_identity_t identity, uint32_t time_us, uint32_t watchdog_timeout_us);

/* Advances the FPGA's clock to `time_us` and evaluates the watchdog: it has expired once
 * `watchdog_timeout_us` have passed since the last kick (at the deadline itself). */
void hal_sim_set_time(skuba_hal_t *hal, uint32_t time_us);

/* When the watchdog cuts the gates unless it is kicked before: last kick + timeout (us,
 * the FPGA's clock, wraps). The simulator ends a physics step there so that the cut
 * lands at the FPGA's own resolution, not at the next step. */
uint32_t hal_sim_watchdog_deadline_us(const skuba_hal_t *hal);

/* Starts a control period (the 600 Hz timer fired): commits the motor outputs written
 * since the previous period (shadow registers) to `out`, then sets the pending flag. */
void hal_sim_tick(skuba_hal_t *hal);

/* True when the watchdog has forced every gate off. The plant must then treat every
 * motor as HAL_DRIVE_OFF whatever `out` says; hal_sim_drive() does that. */
bool hal_sim_gates_forced_off(const skuba_hal_t *hal);

/* The drive the power stage applies to `motor`: out.drive, or HAL_DRIVE_OFF after a
 * watchdog expiry or for an out-of-range motor. */
hal_drive_t hal_sim_drive(const skuba_hal_t *hal, unsigned motor);

/* Byte queues. push returns the number of bytes accepted (the rest count as overrun);
 * pop returns the number of bytes moved into buf. */
size_t hal_sim_queue_push(hal_sim_queue_t *q, const uint8_t *buf, size_t len);
size_t hal_sim_queue_pop(hal_sim_queue_t *q, uint8_t *buf, size_t cap);

#ifdef __cplusplus
}
#endif

#endif
