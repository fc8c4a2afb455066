#include "hal_target.h"

#include "fpga_regs.h"

static inline volatile uint32_t *reg(const skuba_hal_t *hal, uint32_t offset)
{
    return (volatile uint32_t *)(hal->base + offset);
}

static inline uint32_t rd(const skuba_hal_t *hal, uint32_t offset) { return *reg(hal, offset); }

static inline void wr(skuba_hal_t *hal, uint32_t offset, uint32_t value) { *reg(hal, offset) = value; }

hal_target_status_t hal_target_init(skuba_hal_t *hal, uintptr_t base, uint32_t watchdog_timeout_us)
{
    hal->base = base;
    if (rd(hal, FPGA_SYS_ID) != FPGA_ID_VALUE) {
        return HAL_TARGET_BAD_ID;
    }
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        hal_motor_write(hal, m, HAL_DRIVE_OFF, 0u);
        hal_hall_clear_fault(hal, m);
    }
    wr(hal, FPGA_SYS_DEADTIME, HAL_DEADTIME_DEFAULT_CLOCKS);
    wr(hal, FPGA_UART_RADIO + FPGA_UART_DIVISOR, FPGA_UART_RADIO_DIVISOR);
    wr(hal, FPGA_UART_KICKER + FPGA_UART_DIVISOR, FPGA_UART_KICKER_DIVISOR);
    wr(hal, FPGA_SYS_TICK_CLOCKS, HAL_TICK_CLOCKS);
    wr(hal, FPGA_SYS_WDT_TIMEOUT_US, watchdog_timeout_us);
    wr(hal, FPGA_SYS_WDT_KICK, FPGA_WDT_KICK_KEY);
    return HAL_TARGET_OK;
}

uint32_t hal_time_us(const skuba_hal_t *hal) { return rd(hal, FPGA_SYS_TIME_US); }

bool hal_tick_take(skuba_hal_t *hal)
{
    if ((rd(hal, FPGA_SYS_TICK) & FPGA_SYS_TICK_PENDING) == 0u) {
        return false;
    }
    wr(hal, FPGA_SYS_TICK, FPGA_SYS_TICK_PENDING); /* write 1 to clear */
    return true;
}

uint32_t hal_tick_overruns(const skuba_hal_t *hal) { return rd(hal, FPGA_SYS_TICK_OVERRUNS); }

void hal_watchdog_kick(skuba_hal_t *hal) { wr(hal, FPGA_SYS_WDT_KICK, FPGA_WDT_KICK_KEY); }

bool hal_watchdog_expired(const skuba_hal_t *hal)
{
    return (rd(hal, FPGA_SYS_WDT_STATUS) & FPGA_SYS_WDT_EXPIRED) != 0u;
}

void hal_inputs_latch(skuba_hal_t *hal) { wr(hal, FPGA_SYS_LATCH, 1u); }

void hal_hall_read(const skuba_hal_t *hal, unsigned motor, hal_hall_t *out)
{
    if (motor >= HAL_MOTOR_COUNT) {
        *out = (hal_hall_t){0};
        out->invalid_hall = true;
        return;
    }
    const uint32_t b = FPGA_MOTOR_BLOCK(motor);
    const uint32_t hall = rd(hal, b + FPGA_MOTOR_HALL);
    out->hall = (uint8_t)(hall & FPGA_MOTOR_HALL_STATE_MASK);
    out->invalid_hall = (hall & FPGA_MOTOR_HALL_INVALID) != 0u;
    out->bad_transitions = (uint16_t)rd(hal, b + FPGA_MOTOR_HALL_BAD);
    out->edges = (uint16_t)rd(hal, b + FPGA_MOTOR_HALL_EDGES);
    out->last_edge_us = rd(hal, b + FPGA_MOTOR_HALL_LAST_US);
    out->edge_period_us = rd(hal, b + FPGA_MOTOR_HALL_PERIOD_US);
}

void hal_hall_clear_fault(skuba_hal_t *hal, unsigned motor)
{
    if (motor < HAL_MOTOR_COUNT) {
        wr(hal, FPGA_MOTOR_BLOCK(motor) + FPGA_MOTOR_FAULT_CLEAR, 1u);
    }
}

void hal_encoder_read(const skuba_hal_t *hal, unsigned wheel, hal_encoder_t *out)
{
    if (wheel >= HAL_WHEEL_COUNT) {
        *out = (hal_encoder_t){0};
        return;
    }
    const uint32_t b = FPGA_MOTOR_BLOCK(wheel);
    out->count = (uint16_t)rd(hal, b + FPGA_MOTOR_ENC_COUNT);
    out->errors = (uint16_t)rd(hal, b + FPGA_MOTOR_ENC_ERRORS);
}

uint16_t hal_adc_read(const skuba_hal_t *hal, unsigned channel)
{
    if (channel >= (unsigned)HAL_ADC_CHANNELS) {
        return 0u;
    }
    return (uint16_t)(rd(hal, FPGA_ADC_RESULT(channel)) & HAL_ADC_MAX);
}

void hal_identity_read(const skuba_hal_t *hal, hal_identity_t *out)
{
    const uint32_t sw = rd(hal, FPGA_SYS_SWITCHES);
    out->robot_id = (uint8_t)(sw & 0xFu);
    out->team = (uint8_t)((sw >> 4) & 1u);
}

bool hal_estop_active(const skuba_hal_t *hal)
{
    return (rd(hal, FPGA_SYS_SWITCHES) & FPGA_SYS_SWITCHES_ESTOP) != 0u;
}

void hal_motor_write(skuba_hal_t *hal, unsigned motor, hal_drive_t drive, uint16_t duty_clocks)
{
    if (motor >= HAL_MOTOR_COUNT) {
        return;
    }
    const uint32_t b = FPGA_MOTOR_BLOCK(motor);
    uint32_t mode = (uint32_t)drive;
    if (mode != (uint32_t)HAL_DRIVE_FORWARD && mode != (uint32_t)HAL_DRIVE_REVERSE) {
        mode = (uint32_t)HAL_DRIVE_OFF;
        duty_clocks = 0u;
    }
    if (duty_clocks > HAL_PWM_PERIOD_CLOCKS) {
        duty_clocks = HAL_PWM_PERIOD_CLOCKS;
    }
    wr(hal, b + FPGA_MOTOR_DUTY, duty_clocks);
    wr(hal, b + FPGA_MOTOR_CTRL, mode);
}

void hal_deadtime_write(skuba_hal_t *hal, uint16_t clocks) { wr(hal, FPGA_SYS_DEADTIME, clocks); }

static size_t uart_read(skuba_hal_t *hal, uint32_t uart, uint8_t *buf, size_t cap)
{
    size_t n = 0;
    while (n < cap && (rd(hal, uart + FPGA_UART_STATUS) & FPGA_UART_RX_AVAIL) != 0u) {
        buf[n++] = (uint8_t)rd(hal, uart + FPGA_UART_DATA);
    }
    return n;
}

static size_t uart_write(skuba_hal_t *hal, uint32_t uart, const uint8_t *buf, size_t len)
{
    size_t n = 0;
    while (n < len && (rd(hal, uart + FPGA_UART_STATUS) & FPGA_UART_TX_FULL) == 0u) {
        wr(hal, uart + FPGA_UART_DATA, buf[n++]);
    }
    return n;
}

uint32_t hal_radio_rx_dropped(const skuba_hal_t *hal)
{
    return rd(hal, FPGA_UART_RADIO + FPGA_UART_RX_DROPPED) & 0xFFFFu;
}

uint32_t hal_kicker_rx_dropped(const skuba_hal_t *hal)
{
    return rd(hal, FPGA_UART_KICKER + FPGA_UART_RX_DROPPED) & 0xFFFFu;
}

size_t hal_radio_read(skuba_hal_t *hal, uint8_t *buf, size_t cap)
{
    return uart_read(hal, FPGA_UART_RADIO, buf, cap);
}

size_t hal_radio_write(skuba_hal_t *hal, const uint8_t *buf, size_t len)
{
    return uart_write(hal, FPGA_UART_RADIO, buf, len);
}

size_t hal_kicker_read(skuba_hal_t *hal, uint8_t *buf, size_t cap)
{
    return uart_read(hal, FPGA_UART_KICKER, buf, cap);
}

size_t hal_kicker_write(skuba_hal_t *hal, const uint8_t *buf, size_t len)
{
    return uart_write(hal, FPGA_UART_KICKER, buf, len);
}
