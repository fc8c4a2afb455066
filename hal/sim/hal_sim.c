#include "hal_sim.h"

#include <string.h>

#include "common/fixed.h"

void hal_sim_init(skuba_hal_t *hal, hal_identity_t identity, uint32_t time_us, uint32_t watchdog_timeout_us)
{
    memset(hal, 0, sizeof(*hal));
    hal->identity = identity;
    hal->time_us = time_us;
    hal->watchdog_timeout_us = watchdog_timeout_us;
    hal->watchdog_last_kick_us = time_us;
    hal->out.deadtime_clocks = HAL_DEADTIME_DEFAULT_CLOCKS;
}

void hal_sim_set_time(skuba_hal_t *hal, uint32_t time_us)
{
    hal->time_us = time_us;
    if (hal->watchdog_timeout_us != 0u &&
        time_elapsed_us(time_us, hal->watchdog_last_kick_us) >= hal->watchdog_timeout_us) {
        hal->watchdog_expired = true;
    }
}

uint32_t hal_sim_watchdog_deadline_us(const skuba_hal_t *hal)
{
    return hal->watchdog_last_kick_us + hal->watchdog_timeout_us;
}

void hal_sim_tick(skuba_hal_t *hal)
{
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        hal->out.drive[m] = hal->shadow_drive[m];
        hal->out.duty_clocks[m] = hal->shadow_duty_clocks[m];
    }
    if (hal->tick_pending) {
        ++hal->tick_overruns;
    }
    hal->tick_pending = true;
}

bool hal_sim_gates_forced_off(const skuba_hal_t *hal) { return hal->watchdog_expired; }

hal_drive_t hal_sim_drive(const skuba_hal_t *hal, unsigned motor)
{
    if (motor >= HAL_MOTOR_COUNT || hal->watchdog_expired) {
        return HAL_DRIVE_OFF;
    }
    return hal->out.drive[motor];
}

/* The queue is a power-of-two ring: indices wrap with a mask, and bytes move in at most
 * two contiguous runs. */
#define HAL_SIM_QUEUE_MASK (HAL_SIM_QUEUE_BYTES - 1u)
_Static_assert((HAL_SIM_QUEUE_BYTES & HAL_SIM_QUEUE_MASK) == 0u, "queue size must be a power of two");

size_t hal_sim_queue_push(hal_sim_queue_t *q, const uint8_t *buf, size_t len)
{
    const size_t room = HAL_SIM_QUEUE_BYTES - q->count;
    const size_t n = len < room ? len : room;
    const size_t tail = (q->head + q->count) & HAL_SIM_QUEUE_MASK;
    const size_t first = n < HAL_SIM_QUEUE_BYTES - tail ? n : HAL_SIM_QUEUE_BYTES - tail;
    if (n > 0u) {
        memcpy(&q->data[tail], buf, first);
        if (n > first) { /* the ring's wrap: rare */
            memcpy(&q->data[0], buf + first, n - first);
        }
    }
    q->count = (uint16_t)(q->count + n);
    q->overruns += (uint32_t)(len - n);
    return n;
}

size_t hal_sim_queue_pop(hal_sim_queue_t *q, uint8_t *buf, size_t cap)
{
    const size_t n = cap < q->count ? cap : q->count;
    if (n == 0u) {
        return 0u;
    }
    const size_t first = n < HAL_SIM_QUEUE_BYTES - q->head ? n : HAL_SIM_QUEUE_BYTES - q->head;
    memcpy(buf, &q->data[q->head], first);
    if (n > first) { /* the ring's wrap: rare */
        memcpy(buf + first, &q->data[0], n - first);
    }
    q->head = (uint16_t)((q->head + n) & HAL_SIM_QUEUE_MASK);
    q->count = (uint16_t)(q->count - n);
    return n;
}

/* ---- skuba/hal.h ---- */

uint32_t hal_time_us(const skuba_hal_t *hal) { return hal->time_us; }

bool hal_tick_take(skuba_hal_t *hal)
{
    const bool pending = hal->tick_pending;
    hal->tick_pending = false;
    return pending;
}

uint32_t hal_tick_overruns(const skuba_hal_t *hal) { return hal->tick_overruns; }

void hal_watchdog_kick(skuba_hal_t *hal)
{
    if (!hal->watchdog_expired) {
        hal->watchdog_last_kick_us = hal->time_us;
    }
}

bool hal_watchdog_expired(const skuba_hal_t *hal) { return hal->watchdog_expired; }

void hal_inputs_latch(skuba_hal_t *hal) { hal->latched = hal->live; }

void hal_hall_read(const skuba_hal_t *hal, unsigned motor, hal_hall_t *out)
{
    if (motor >= HAL_MOTOR_COUNT) {
        *out = (hal_hall_t){0};
        out->invalid_hall = true;
        return;
    }
    *out = hal->latched.hall[motor];
}

void hal_hall_clear_fault(skuba_hal_t *hal, unsigned motor)
{
    if (motor < HAL_MOTOR_COUNT) {
        hal->live.hall[motor].invalid_hall = false;
        hal->latched.hall[motor].invalid_hall = false;
        hal->out.hall_fault_clear[motor] = true;
    }
}

void hal_encoder_read(const skuba_hal_t *hal, unsigned wheel, hal_encoder_t *out)
{
    if (wheel >= HAL_WHEEL_COUNT) {
        *out = (hal_encoder_t){0};
        return;
    }
    *out = hal->latched.encoder[wheel];
}

uint16_t hal_adc_read(const skuba_hal_t *hal, unsigned channel)
{
    if (channel >= (unsigned)HAL_ADC_CHANNELS) {
        return 0u;
    }
    const uint16_t v = hal->latched.adc[channel];
    return v > HAL_ADC_MAX ? (uint16_t)HAL_ADC_MAX : v;
}

void hal_identity_read(const skuba_hal_t *hal, hal_identity_t *out) { *out = hal->identity; }

bool hal_estop_active(const skuba_hal_t *hal) { return hal->estop; }

void hal_motor_write(skuba_hal_t *hal, unsigned motor, hal_drive_t drive, uint16_t duty_clocks)
{
    if (motor >= HAL_MOTOR_COUNT) {
        return;
    }
    if (drive != HAL_DRIVE_FORWARD && drive != HAL_DRIVE_REVERSE) {
        drive = HAL_DRIVE_OFF;
        duty_clocks = 0u;
    }
    hal->shadow_drive[motor] = drive;
    hal->shadow_duty_clocks[motor] =
        duty_clocks > HAL_PWM_PERIOD_CLOCKS ? (uint16_t)HAL_PWM_PERIOD_CLOCKS : duty_clocks;
}

void hal_deadtime_write(skuba_hal_t *hal, uint16_t clocks) { hal->out.deadtime_clocks = clocks; }

size_t hal_radio_read(skuba_hal_t *hal, uint8_t *buf, size_t cap)
{
    return hal_sim_queue_pop(&hal->radio_rx, buf, cap);
}

size_t hal_radio_write(skuba_hal_t *hal, const uint8_t *buf, size_t len)
{
    return hal_sim_queue_push(&hal->radio_tx, buf, len);
}

size_t hal_kicker_read(skuba_hal_t *hal, uint8_t *buf, size_t cap)
{
    return hal_sim_queue_pop(&hal->kicker_rx, buf, cap);
}

size_t hal_kicker_write(skuba_hal_t *hal, const uint8_t *buf, size_t len)
{
    return hal_sim_queue_push(&hal->kicker_tx, buf, len);
}

uint32_t hal_radio_rx_dropped(const skuba_hal_t *hal) { return hal->radio_rx.overruns; }

uint32_t hal_kicker_rx_dropped(const skuba_hal_t *hal) { return hal->kicker_rx.overruns; }
