/*
 * The hardware abstraction layer: the only way firmware reaches hardware.
 *
 * One contract, two sides:
 *   hal/target  the FPGA's memory-mapped cores on the robot (docs/hal.md has the map)
 *   hal/sim     a plain struct the simulator fills and reads (hal/sim/hal_sim.h)
 * Every call takes the context pointer of one robot's hardware, so any number of robots
 * can run in one process. No function blocks; none allocates.
 *
 * Division of work with the FPGA. The FPGA runs what must be fast: six-step
 * commutation from the hall sensors, PWM with dead-time, quadrature decoding, hall edge
 * time capture, the watchdog. The firmware keeps the reference models of that logic in
 * firmware/motor (the simulator evaluates those models), and runs everything at the
 * 600 Hz tick on the soft core: speed estimation, filters, controllers, supervision,
 * radio and kicker link.
 *
 * Motor indices: 0..3 are the wheel motors (EC45 flat, hall + quadrature encoder),
 * 4 is the dribbler (EC16, hall only).
 */
#ifndef SKUBA_HAL_H
#define SKUBA_HAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One robot's hardware; each side defines the struct. */
typedef struct skuba_hal skuba_hal_t;

/* ---- Fixed properties of the main board ----------------------------------------- */
#define HAL_FPGA_CLOCK_HZ 30000000u                       /* soft core and cores' clock (30 MIPS) */
#define HAL_TICK_HZ 600u                                  /* control loop rate */
#define HAL_TICK_CLOCKS (HAL_FPGA_CLOCK_HZ / HAL_TICK_HZ) /* 50,000 clocks per tick */
#define HAL_PWM_PERIOD_CLOCKS 1500u                       /* edge-aligned PWM: 30 MHz / 1500 = 20 kHz */
#define HAL_DEADTIME_DEFAULT_CLOCKS 15u                   /* 500 ns at 30 MHz */

#define HAL_WHEEL_COUNT 4u
#define HAL_MOTOR_COUNT 5u
#define HAL_MOTOR_DRIBBLER 4u

/* ADC: 12-bit results. Motor current: bipolar around mid-scale, 5 mA per count
 * (±10.24 A). Battery: 5 mV per count after the divider (0 .. 20.475 V). */
#define HAL_ADC_MAX 4095u
#define HAL_ADC_CURRENT_ZERO 2048
#define HAL_ADC_CURRENT_MA_PER_COUNT 5
#define HAL_ADC_BATTERY_MV_PER_COUNT 5
enum hal_adc_channel {
    HAL_ADC_CURRENT_0 = 0, /* motor n current: HAL_ADC_CURRENT_0 + n */
    HAL_ADC_BATTERY = 5,
    HAL_ADC_CHANNELS = 6
};

/* ---- Time and the control tick -------------------------------------------------- */

/* Free-running microsecond counter; wraps modulo 2^32 (compare with common/fixed.h). */
uint32_t hal_time_us(const skuba_hal_t *hal);

/* True when a control period (1/600 s) has started since the previous true result;
 * clears the pending flag. Returns false while no new period has begun. If the
 * firmware overran a whole period, the overrun is counted (hal_tick_overruns). */
bool hal_tick_take(skuba_hal_t *hal);

/* Number of control periods that began while the previous one was still pending. */
uint32_t hal_tick_overruns(const skuba_hal_t *hal);

/* Restarts the FPGA watchdog. If it is not kicked within its timeout (set by the
 * side's init; 5 ms on the robot) the FPGA forces every gate off until reset. */
void hal_watchdog_kick(skuba_hal_t *hal);

/* True when the watchdog has expired since power-up (latched). */
bool hal_watchdog_expired(const skuba_hal_t *hal);

/* ---- Inputs, latched together ----------------------------------------------------- */

/* Latches every sensor register (encoders, hall status and capture, ADC) at one
 * instant, so that one tick reads a consistent set. Call once at the start of a tick. */
void hal_inputs_latch(skuba_hal_t *hal);

/* Hall sensors and the commutation core of one motor, as latched. */
typedef struct {
    uint8_t hall;             /* glitch-filtered hall state: bit0 = H1, bit1 = H2, bit2 = H3 */
    bool invalid_hall;        /* 000 or 111 seen since the last clear (core floated all phases) */
    uint16_t bad_transitions; /* wrapping count of impossible hall transitions (skipped steps) */
    uint16_t edges;           /* wrapping count of valid hall edges */
    uint32_t last_edge_us;    /* hal_time_us() of the latest valid edge */
    uint32_t edge_period_us;  /* time between the latest two valid edges; 0 before two edges */
} hal_hall_t;
void hal_hall_read(const skuba_hal_t *hal, unsigned motor, hal_hall_t *out);

/* Clears the latched invalid-hall flag of one motor. */
void hal_hall_clear_fault(skuba_hal_t *hal, unsigned motor);

/* Quadrature decoder of one wheel (motor 0..3), as latched. */
typedef struct {
    uint16_t count;  /* wrapping up/down count, 1440 per wheel revolution; + is forward */
    uint16_t errors; /* wrapping count of illegal (double-step) transitions */
} hal_encoder_t;
void hal_encoder_read(const skuba_hal_t *hal, unsigned wheel, hal_encoder_t *out);

/* One ADC result (0..HAL_ADC_MAX), as latched. */
uint16_t hal_adc_read(const skuba_hal_t *hal, unsigned channel);

/* Robot identity from the board's DIP switches: id 0..15 and team (0 blue, 1 yellow). */
typedef struct {
    uint8_t robot_id;
    uint8_t team;
} hal_identity_t;
void hal_identity_read(const skuba_hal_t *hal, hal_identity_t *out);

/* True while the robot's emergency-stop switch is pressed. */
bool hal_estop_active(const skuba_hal_t *hal);

/* ---- Power stage ----------------------------------------------------------------- */

typedef enum {
    HAL_DRIVE_OFF = 0,     /* every gate off: the motor coasts */
    HAL_DRIVE_FORWARD = 1, /* six-step commutation, positive torque */
    HAL_DRIVE_REVERSE = 2  /* six-step commutation, negative torque */
} hal_drive_t;

/* Sets the commutation direction and PWM duty (0..HAL_PWM_PERIOD_CLOCKS clocks of high
 * time per period) of one motor. Values above the period are clamped to it. The core
 * inserts dead-time at every edge, direction reversal included. The values take effect
 * at the start of the next control period (shadow registers committed by the tick
 * timer), so the delay from a tick's inputs to its outputs is one period whatever the
 * firmware's compute time. */
void hal_motor_write(skuba_hal_t *hal, unsigned motor, hal_drive_t drive, uint16_t duty_clocks);

/* Sets the dead-time of every phase in FPGA clocks. */
void hal_deadtime_write(skuba_hal_t *hal, uint16_t clocks);

/* ---- Byte links: the radio module and the kicker board ------------------------------ */

/* Moves up to `cap` received bytes into `buf`; returns how many. Never blocks. */
size_t hal_radio_read(skuba_hal_t *hal, uint8_t *buf, size_t cap);
/* Queues up to `len` bytes for sending; returns how many were accepted. */
size_t hal_radio_write(skuba_hal_t *hal, const uint8_t *buf, size_t len);
/* Same for the serial link to the kicker board. */
size_t hal_kicker_read(skuba_hal_t *hal, uint8_t *buf, size_t cap);
size_t hal_kicker_write(skuba_hal_t *hal, const uint8_t *buf, size_t len);
/* Wrapping counts of received bytes each UART dropped because its FIFO was full (the
 * FPGA counts 16 bits). The firmware reports the increase. */
uint32_t hal_radio_rx_dropped(const skuba_hal_t *hal);
uint32_t hal_kicker_rx_dropped(const skuba_hal_t *hal);

#ifdef __cplusplus
}
#endif

#endif
