/*
 * Main board firmware entry on the soft core.
 *
 * Every firmware state struct lives in main()'s frame (main never returns): no mutable
 * globals, the same code runs many robots in the simulator.
 */
#include <stdint.h>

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
    for (;;) {
        if (!hal_tick_take(&hal)) {
            continue;
        }
        hal_inputs_latch(&hal);
        for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
            hal_motor_write(&hal, m, HAL_DRIVE_OFF, 0u);
        }
        hal_watchdog_kick(&hal);
    }
}
