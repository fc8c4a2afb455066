// Six-step commutation as the simulated power stage applies it.
//
// The hall sensors are physics: which state each 60 deg electrical sector produces is
// the motor's (kHallOfSector). Which phases the FPGA energises for a hall state is
// firmware: the simulator evaluates the firmware's reference model of the FPGA core
// (firmware/motor/commutation.h), so the simulated robot commutates exactly as the real
// one would. docs/simulator.md, "Commutation".
//
// Conventions
//   hall bit0 = H1 = phase A's sensor, bit1 = H2 = phase B, bit2 = H3 = phase C.
//   Electrical angle theta_e (0..360 deg), counted in the motor's positive direction:
//     H1 = 1 for theta_e in [0, 180), H2 = 1 in [120, 300), H3 = 1 in [240, 360) u [0, 60).
//   Back-EMF shape of phase A: +1 on [0, 120], ramps to -1 over [120, 180], -1 on
//   [180, 300], ramps back over [300, 360]; B lags A by 120 deg, C by 240 deg.
//
//   sector  theta_e     hall (H3 H2 H1)  forward: high  low
//     0     [  0,  60)  5  (1 0 1)                 A     B
//     1     [ 60, 120)  1  (0 0 1)                 A     C
//     2     [120, 180)  3  (0 1 1)                 B     C
//     3     [180, 240)  2  (0 1 0)                 B     A
//     4     [240, 300)  6  (1 1 0)                 C     A
//     5     [300, 360)  4  (1 0 0)                 C     B
//   Forward rotation visits hall 5, 1, 3, 2, 6, 4; the firmware's table energises the
//   pair on its back-EMF flat tops, so forward drive gives positive torque at every angle.
#pragma once

#include <cstdint>

extern "C" {
#include "motor/commutation.h"
}
#include "skuba/hal.h"

namespace skuba::sim {

constexpr int kPhaseA = 0;
constexpr int kPhaseB = 1;
constexpr int kPhaseC = 2;
constexpr int kNoPhase = -1;

struct CommutationStep {
    int high; // phase index driven to the PWM-ed supply, or kNoPhase
    int low;  // phase index held at ground, or kNoPhase
};

// Hall state of each 60 deg electrical sector (the sensors' physics).
constexpr std::uint8_t kHallOfSector[6] = {5, 1, 3, 2, 6, 4};

// The phases the FPGA's commutation core energises: the firmware's reference model.
inline CommutationStep commutation(std::uint8_t hall, hal_drive_t drive)
{
    const commutation_t c = commutation_lookup(hall, static_cast<motor_drive_t>(drive));
    if (!c.valid) {
        return {kNoPhase, kNoPhase};
    }
    return {static_cast<int>(c.high_phase), static_cast<int>(c.low_phase)};
}

} // namespace skuba::sim
