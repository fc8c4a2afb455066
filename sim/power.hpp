// Robot power: the 4-cell LiPo shared by every load, and an i^2 t fuse.
#pragma once

#include "sim/decay.hpp"

namespace skuba::sim {

struct BatteryParams {
    int cells = 4;
    double capacity_ah = 2.2;
    double internal_resistance_ohm = 0.08; // cells + connector + wiring
    double initial_state_of_charge = 0.5;  // 0.5: 3.7 V per cell, 14.8 V nominal
};

// Open-circuit voltage per cell: 3.2 V empty .. 4.2 V full, linear in the state of
// charge (the flat middle of a LiPo curve); terminal = OCV - R_int * I.
class Battery {
public:
    explicit Battery(const BatteryParams &params = {});

    double open_circuit_v() const;
    // Terminal voltage at the load current of the latest update.
    double terminal_v() const { return terminal_v_; }
    double terminal_v_at(double current_a) const;
    double state_of_charge() const { return soc_; }
    double load_current_a() const { return load_current_a_; }

    // Draws current_a (negative: charging) for dt_s.
    void update(double current_a, double dt_s);

private:
    BatteryParams params_;
    double soc_;
    double load_current_a_ = 0.0;
    double terminal_v_;
};

struct FuseParams {
    double rated_current_a = 1.0;  // carried indefinitely
    double melting_i2t_a2s = 0.5;  // adiabatic melting integral
    double min_fusing_ratio = 1.5; // blows eventually above ratio * rated
};

// Thermal i^2 t model: dH/dt = i^2 - H / tau, blows when H reaches the melting integral;
// tau = i2t / (ratio * rated)^2 so that the fuse holds below ratio * rated forever and
// blows after about i2t / i^2 for large currents.
class Fuse {
public:
    explicit Fuse(const FuseParams &params = {});
    void update(double current_a, double dt_s);
    bool blown() const { return blown_; }
    double heat_a2s() const { return heat_a2s_; }
    double time_constant_s() const { return tau_s_; }
    void replace()
    {
        blown_ = false;
        heat_a2s_ = 0.0;
    }

private:
    FuseParams params_;
    double tau_s_;
    double heat_a2s_ = 0.0;
    bool blown_ = false;
    DecayOverInterval decay_over_; // exp(-dt / tau) of an update
};

} // namespace skuba::sim
