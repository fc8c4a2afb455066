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

#ifdef __cplusplus
}
#endif

#endif
