/*
 * Main board firmware entry on the soft core.
 *
 * The robot's state lives in main()'s frame (main never returns): the firmware has no
 * mutable globals, and the same robot code runs many robots in the simulator.
 */
#include <stdint.h>

#include "app/robot_app.h"
#include "fpga_regs.h"
#include "hal_target.h"

/* Watchdog: 5 ms without a kick (three missed ticks) forces every gate off. */
#define WATCHDOG_TIMEOUT_US 5000u

int main(void)
{
    skuba_hal_t hal;
    if (hal_target_init(&hal, FPGA_BASE, WATCHDOG_TIMEOUT_US) != HAL_TARGET_OK) {
        return 1; /* wrong bitstream: park, the watchdog keeps the gates off */
    }
    hal_identity_t id;
    hal_identity_read(&hal, &id);
    robot_config_t cfg;
    robot_config_default(&cfg, id.team, id.robot_id);
    robot_t robot;
    if (!robot_init(&robot, &cfg, hal_time_us(&hal))) {
        return 1;
    }
    for (;;) {
        (void)robot_app_tick(&hal, &robot);
    }
}
