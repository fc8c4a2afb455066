// The simulator's six-step commutation table: hall state -> (high phase, low phase) for
// forward drive. This is the one place that defines it (docs/simulator.md, "Commutation").
//
// Conventions
//   hall bit0 = H1 = phase A's sensor, bit1 = H2 = phase B, bit2 = H3 = phase C.
//   Electrical angle theta_e (0..360 deg), counted in the motor's positive direction:
//     H1 = 1 for theta_e in [0, 180), H2 = 1 in [120, 300), H3 = 1 in [240, 360) u [0, 60).
//   Back-EMF shape of phase A: +1 on [0, 120], ramps to -1 over [120, 180], -1 on
//   [180, 300], ramps back over [300, 360]; B lags A by 120 deg, C by 240 deg.
//   Sensors are aligned so that in every 60 deg sector the energised pair sits on its flat
//   tops: forward drive gives positive torque at every angle.
//
//   sector  theta_e     hall (H3 H2 H1)  high  low
//     0     [  0,  60)  5  (1 0 1)        A     B
//     1     [ 60, 120)  1  (0 0 1)        A     C
//     2     [120, 180)  3  (0 1 1)        B     C
//     3     [180, 240)  2  (0 1 0)        B     A
//     4     [240, 300)  6  (1 1 0)        C     A
//     5     [300, 360)  4  (1 0 0)        C     B
//   Forward rotation visits hall 5, 1, 3, 2, 6, 4. Reverse drive swaps high and low.
//   Hall 0 and 7 are invalid: every phase floats.
#pragma once

#include <cstdint>

namespace skuba::sim {

constexpr int kPhaseA = 0;
constexpr int kPhaseB = 1;
constexpr int kPhaseC = 2;
constexpr int kNoPhase = -1;

struct CommutationStep {
    int high;  // phase index driven to the PWM-ed supply, or kNoPhase
    int low;   // phase index held at ground, or kNoPhase
};

// Indexed by the 3-bit hall state.
constexpr CommutationStep kForwardCommutation[8] = {
    {kNoPhase, kNoPhase},  // 000 invalid
    {kPhaseA, kPhaseC},    // 001 sector 1
    {kPhaseB, kPhaseA},    // 010 sector 3
    {kPhaseB, kPhaseC},    // 011 sector 2
    {kPhaseC, kPhaseB},    // 100 sector 5
    {kPhaseA, kPhaseB},    // 101 sector 0
    {kPhaseC, kPhaseA},    // 110 sector 4
    {kNoPhase, kNoPhase},  // 111 invalid
};

// Hall state of each 60 deg electrical sector.
constexpr std::uint8_t kHallOfSector[6] = {5, 1, 3, 2, 6, 4};

constexpr CommutationStep commutation(std::uint8_t hall, bool forward) {
    const CommutationStep s = kForwardCommutation[hall & 7u];
    return forward ? s : CommutationStep{s.low, s.high};
}

}  // namespace skuba::sim
