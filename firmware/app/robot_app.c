#include "app/robot_app.h"

bool robot_app_read_inputs(skuba_hal_t *hal, robot_inputs_t *in, uint8_t radio_rx[ROBOT_RADIO_RX_MAX],
                           uint8_t kicker_rx[ROBOT_KICKER_RX_MAX])
{
    if (!hal_tick_take(hal)) {
        return false;
    }
    hal_inputs_latch(hal);
    in->now_us = hal_time_us(hal);
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        hal_hall_read(hal, m, &in->hall[m]);
    }
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        hal_encoder_read(hal, w, &in->encoder[w]);
    }
    for (unsigned c = 0; c < (unsigned)HAL_ADC_CHANNELS; ++c) {
        in->adc[c] = hal_adc_read(hal, c);
    }
    in->estop = hal_estop_active(hal);
    in->watchdog_expired = hal_watchdog_expired(hal);
    in->tick_overruns = hal_tick_overruns(hal);
    in->radio_rx_dropped = hal_radio_rx_dropped(hal);
    in->kicker_rx_dropped = hal_kicker_rx_dropped(hal);
    in->radio_rx = radio_rx;
    in->radio_rx_len = hal_radio_read(hal, radio_rx, ROBOT_RADIO_RX_MAX);
    in->kicker_rx = kicker_rx;
    in->kicker_rx_len = hal_kicker_read(hal, kicker_rx, ROBOT_KICKER_RX_MAX);
    return true;
}

void robot_app_write_outputs(skuba_hal_t *hal, const robot_outputs_t *out)
{
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        hal_motor_write(hal, m, (hal_drive_t)out->drive[m], out->duty_clocks[m]);
        if (out->clear_hall_fault[m]) {
            hal_hall_clear_fault(hal, m);
        }
    }
    (void)hal_kicker_write(hal, out->kicker_tx, out->kicker_tx_len);
    (void)hal_radio_write(hal, out->radio_tx, out->radio_tx_len);
    hal_watchdog_kick(hal);
}

bool robot_app_tick(skuba_hal_t *hal, robot_t *robot)
{
    robot_inputs_t in;
    uint8_t radio_rx[ROBOT_RADIO_RX_MAX];
    uint8_t kicker_rx[ROBOT_KICKER_RX_MAX];
    if (!robot_app_read_inputs(hal, &in, radio_rx, kicker_rx)) {
        return false;
    }
    robot_outputs_t out;
    robot_step(robot, &in, &out);
    robot_app_write_outputs(hal, &out);
    return true;
}
