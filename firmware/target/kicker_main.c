/*
 * Kicker board firmware entry on its soft core.
 *
 * All state lives in main()'s frame (no mutable globals); the loop itself is
 * app/kicker_app.c, which the simulator runs too. Memory budget: kicker_board.ld and
 * docs/kicker.md.
 */
#include <stdint.h>

#include "app/kicker_app.h"
#include "kicker_fpga_regs.h"
#include "kicker_hal_target.h"

/* Watchdog: 5 ms without a kick (five missed ticks) forces charger and coils off. */
#define WATCHDOG_TIMEOUT_US 5000u

int main(void)
{
    skuba_kicker_hal_t hal;
    if (kicker_hal_target_init(&hal, KFPGA_BASE, KICKER_HAL_CLOCK_HZ / KLINK_BAUD, WATCHDOG_TIMEOUT_US) !=
        KICKER_HAL_TARGET_OK) {
        return 1; /* wrong bitstream: park; the watchdog keeps charger and coils off */
    }
    kicker_config_t config;
    kicker_config_default(&config);
    config.cap_mv_per_count = KICKER_HAL_CAP_MV_PER_COUNT;
    kicker_app_t app;
    (void)kicker_app_init(&app, &config, &hal);
    for (;;) {
        (void)kicker_app_tick(&hal, &app);
    }
}
