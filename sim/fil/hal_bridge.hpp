// Glue between a robot plant and the simulator side of the HAL (hal/sim/hal_sim.h):
// the plant's sensor values become the FPGA's live registers, the power stage reads the
// firmware's motor outputs (forced off after a watchdog expiry).
#pragma once

#include "hal_sim.h"
#include "sim/world.hpp"

namespace skuba::sim {

// Writes raw hall states, encoder counts and ADC results into hal->live. The FPGA core
// fields derived from hall edges (edges, edge times, invalid flags) belong to the
// firmware's reference model of that core and are left untouched.
void write_sensors_to_hal(const RobotSensors &sensors, skuba_hal_t *hal);

// The power stage's view of the firmware's outputs; charge_enable is left false (the
// kicker board is reached over its serial link, not through these registers).
RobotCommands read_commands_from_hal(const skuba_hal_t *hal);

} // namespace skuba::sim
