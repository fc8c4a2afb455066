#include "sim/fil/hal_bridge.hpp"

namespace skuba::sim {

void write_sensors_to_hal(const RobotSensors &sensors, skuba_hal_t *hal)
{
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        hal->live.hall[m].hall = sensors.hall[m];
    }
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        hal->live.encoder[w].count = sensors.encoder[w];
    }
    for (unsigned c = 0; c < HAL_ADC_CHANNELS; ++c) {
        hal->live.adc[c] = sensors.adc[c];
    }
}

RobotCommands read_commands_from_hal(const skuba_hal_t *hal)
{
    RobotCommands c;
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        c.motor[m].drive = hal_sim_drive(hal, m);
        c.motor[m].duty_clocks = hal->out.duty_clocks[m];
        c.motor[m].deadtime_clocks = hal->out.deadtime_clocks;
    }
    return c;
}

} // namespace skuba::sim
