/*
 * The robot loop over the HAL: what the target's main() and the simulator both call.
 */
#ifndef SKUBA_FW_APP_ROBOT_APP_H
#define SKUBA_FW_APP_ROBOT_APP_H

#include <stdbool.h>

#include "app/robot.h"
#include "skuba/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* When a control period has begun: latches the inputs, reads the radio and kicker
 * bytes, runs robot_step, writes the power stage, sends the frames and kicks the
 * watchdog; returns true. Returns false (doing nothing) when no period has begun. */
bool robot_app_tick(skuba_hal_t *hal, robot_t *robot);

/* The two halves of robot_app_tick, for callers that look at what robot_step sees (the
 * simulator's input recorder, tests/pil/robot/record_robot_trace.cpp).
 * robot_app_read_inputs: when a control period has begun, latches the inputs and moves
 * the received radio and kicker bytes into the caller's buffers, which `in` then points
 * to; returns true. Returns false (doing nothing) when no period has begun.
 * robot_app_write_outputs: writes the power stage, sends the frames, kicks the watchdog. */
bool robot_app_read_inputs(skuba_hal_t *hal, robot_inputs_t *in, uint8_t radio_rx[ROBOT_RADIO_RX_MAX],
                           uint8_t kicker_rx[ROBOT_KICKER_RX_MAX]);
void robot_app_write_outputs(skuba_hal_t *hal, const robot_outputs_t *out);

#ifdef __cplusplus
}
#endif

#endif
