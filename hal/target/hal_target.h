/*
 * The target side of the HAL: the FPGA's memory-mapped cores (fpga_regs.h).
 */
#ifndef SKUBA_HAL_TARGET_H
#define SKUBA_HAL_TARGET_H

#include <stdint.h>

#include "skuba/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

struct skuba_hal {
    uintptr_t base; /* address of the SYS block; FPGA_BASE on the robot */
};

/* Result of hal_target_init. */
typedef enum {
    HAL_TARGET_OK = 0,
    HAL_TARGET_BAD_ID = 1 /* the FPGA bitstream is not the one this firmware expects */
} hal_target_status_t;

/* Binds `hal` to the cores at `base`, checks the FPGA identification, switches every
 * motor off, and arms the watchdog with `watchdog_timeout_us`. */
hal_target_status_t hal_target_init(skuba_hal_t *hal, uintptr_t base, uint32_t watchdog_timeout_us);

#ifdef __cplusplus
}
#endif

#endif
