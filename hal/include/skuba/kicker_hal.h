/*
 * The kicker board's hardware abstraction layer: the only way the kicker firmware
 * (firmware/kicker, image firmware/target/kicker_main.c) reaches its hardware.
 *
 * One contract, two sides, like the main board's skuba/hal.h:
 *   hal/target  the kicker FPGA's memory-mapped cores (kicker_fpga_regs.h has the map)
 *   hal/sim     a plain struct the simulator fills and reads (hal/sim/kicker_hal_sim.h)
 * Every call takes the context pointer of one kicker board, so any number of boards
 * can run in one process. No function blocks; none allocates.
 *
 * Division of work: the hardware keeps the last line of defence on its own. The pulse
 * timer ends every pulse after its width, refuses widths above its hardware cap and a
 * new pulse while one runs, and gates the charger off while a pulse runs. The watchdog,
 * when not kicked in time, switches charger and both coils off until reset. The
 * firmware decides everything else (kicker/kicker.h) at the 1 kHz tick.
 */
#ifndef SKUBA_KICKER_HAL_H
#define SKUBA_KICKER_HAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One kicker board's hardware; each side defines the struct. */
typedef struct skuba_kicker_hal skuba_kicker_hal_t;

/* ---- Fixed properties of the kicker board ---------------------------------------- */
#define KICKER_HAL_CLOCK_HZ 30000000u   /* soft core and cores' clock */
#define KICKER_HAL_TICK_HZ 1000u        /* firmware tick */
#define KICKER_HAL_ADC_MAX 4095u        /* 12-bit capacitor voltage ADC */
#define KICKER_HAL_CAP_MV_PER_COUNT 75u /* divider: 307.1 V full scale */
#define KICKER_HAL_PULSE_CAP_US 10000u  /* hardware cap of the pulse timer */
#define KICKER_HAL_WATCHDOG_DEFAULT_US 5000u

typedef enum { KICKER_HAL_COIL_KICK = 0, KICKER_HAL_COIL_CHIP = 1 } kicker_hal_coil_t;

/* ---- Time, tick, watchdog ---------------------------------------------------------- */

/* Free-running microsecond counter; wraps modulo 2^32 (compare with common/fixed.h). */
uint32_t kicker_hal_time_us(const skuba_kicker_hal_t *hal);

/* True when a tick period (1 ms) began since the previous true result; clears it.
 * Periods that begin while one is pending are counted as overruns. */
bool kicker_hal_tick_take(skuba_kicker_hal_t *hal);
uint32_t kicker_hal_tick_overruns(const skuba_kicker_hal_t *hal);

/* Restarts the watchdog; when it expires, charger and coils are forced off until reset. */
void kicker_hal_watchdog_kick(skuba_kicker_hal_t *hal);
/* True when the watchdog has expired since power-up (latched). */
bool kicker_hal_watchdog_expired(const skuba_kicker_hal_t *hal);
/* True when the latest reset was caused by the watchdog (survives the reset). */
bool kicker_hal_reset_by_watchdog(const skuba_kicker_hal_t *hal);

/* ---- Sensors ----------------------------------------------------------------------- */

/* Capacitor voltage: the latest conversion (0..KICKER_HAL_ADC_MAX counts) and the
 * conversion counter, which changes with every conversion (a stuck ADC stops it). */
typedef struct {
    uint16_t counts;
    uint16_t seq;
} kicker_hal_cap_t;
void kicker_hal_cap_read(const skuba_kicker_hal_t *hal, kicker_hal_cap_t *out);

/* Breakbeam, raw (not debounced): true when the beam is interrupted (ball present). */
bool kicker_hal_breakbeam(const skuba_kicker_hal_t *hal);

/* ---- Outputs ----------------------------------------------------------------------- */

/* Switches the flyback charger on or off (forced off while a pulse runs, after a
 * watchdog expiry). */
void kicker_hal_charger_enable(skuba_kicker_hal_t *hal, bool on);

/* Starts one pulse of `width_us` on a coil. Returns false, and does nothing, when a
 * pulse is running, the coil is unknown, the width is 0 or above KICKER_HAL_PULSE_CAP_US,
 * or the watchdog has expired. */
bool kicker_hal_pulse_start(skuba_kicker_hal_t *hal, kicker_hal_coil_t coil, uint16_t width_us);

/* True while a pulse runs. */
bool kicker_hal_pulse_busy(const skuba_kicker_hal_t *hal);

/* ---- Serial link to the main board ------------------------------------------------- */

/* Moves up to `cap` received bytes into `buf`; returns how many. Never blocks. */
size_t kicker_hal_link_read(skuba_kicker_hal_t *hal, uint8_t *buf, size_t cap);
/* Wrapping count of received bytes the UART dropped because its FIFO was full. */
uint32_t kicker_hal_link_rx_dropped(const skuba_kicker_hal_t *hal);
/* Queues up to `len` bytes for sending; returns how many were accepted. */
size_t kicker_hal_link_write(skuba_kicker_hal_t *hal, const uint8_t *buf, size_t len);

#ifdef __cplusplus
}
#endif

#endif
