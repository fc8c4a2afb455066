// The kicker board's power section as a plant: capacitor, current-limited charger,
// solenoid pulses (flat and chip), see docs/simulator.md, "Kicker".
#pragma once

#include "common/team.hpp"

namespace skuba::sim {

struct KickerParams {
    double capacitance_f = 2200e-6;
    double max_voltage_v = 220.0;            // charger stops here (hardware limit)
    double charger_max_current_a = 1.5;      // output current limit at low voltage
    double charger_max_input_power_w = 40.0; // flyback input power limit
    double charger_efficiency = 0.8;
    double leakage_resistance_ohm = 200e3; // bleeder + capacitor leakage
    double coil_resistance_ohm = 4.0;      // solenoid + switch, both kickers
    double flat_efficiency = 0.05;         // capacitor energy -> ball kinetic energy
    double chip_efficiency = 0.035;
    double max_flat_speed_m_s = 8.0;
    double max_chip_speed_m_s = 6.0;
    double chip_angle_deg = 45.0;
    double max_pulse_s = 0.010; // the board never fires longer
    double ball_mass_kg = 0.046;
};

struct KickResult {
    double energy_drawn_j = 0.0;
    double capacitor_before_v = 0.0;
    double capacitor_after_v = 0.0;
    double ball_speed_m_s = 0.0; // along the launch direction, if a ball is there
};

class KickerPlant {
public:
    explicit KickerPlant(const KickerParams &params = {});
    const KickerParams &params() const { return params_; }

    void set_charge_enable(bool enable) { charge_enable_ = enable; }
    bool charge_enable() const { return charge_enable_; }
    double capacitor_v() const { return capacitor_v_; }
    void set_capacitor_v(double v) { capacitor_v_ = v; }

    // Charges (or leaks) for dt_s; returns the current drawn from the battery.
    double update(double dt_s, double battery_v);

    // Fires one solenoid for pulse_s: the capacitor discharges through the coil,
    //   V(t) = V0 exp(-t / (R C)),  E = C V0^2 / 2 (1 - exp(-2 T / (R C))),
    // and the ball gets sqrt(2 eta E / m), capped at the type's maximum speed.
    KickResult fire(KickKind type, double pulse_s);

    // The speed fire() would give, without discharging.
    double predicted_speed_m_s(KickKind type, double pulse_s, double capacitor_v) const;

private:
    KickerParams params_;
    bool charge_enable_ = false;
    double capacitor_v_ = 0.0;
};

} // namespace skuba::sim
