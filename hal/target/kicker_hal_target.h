/*
 * The target side of the kicker board's HAL: its FPGA's memory-mapped cores
 * (kicker_fpga_regs.h).
 */
#ifndef SKUBA_KICKER_HAL_TARGET_H
#define SKUBA_KICKER_HAL_TARGET_H

#include <stdint.h>

#include "skuba/kicker_hal.h"

#ifdef __cplusplus
extern "C" {
#endif

struct skuba_kicker_hal {
    uintptr_t base; /* address of the KSYS block; KFPGA_BASE on the board */
};

typedef enum {
    KICKER_HAL_TARGET_OK = 0,
    KICKER_HAL_TARGET_BAD_ID = 1 /* not the bitstream this firmware expects */
} kicker_hal_target_status_t;

/* Binds `hal` to the cores at `base`, checks the identification, switches the charger
 * off, sets the link UART to `uart_divisor` clocks per bit and arms the watchdog. */
kicker_hal_target_status_t kicker_hal_target_init(skuba_kicker_hal_t *hal, uintptr_t base,
                                                  uint32_t uart_divisor, uint32_t watchdog_timeout_us);

#ifdef __cplusplus
}
#endif

#endif
