#include "sim/kicker.hpp"

#include <algorithm>
#include <cmath>

namespace skuba::sim {

KickerPlant::KickerPlant(const KickerParams &params) : params_(params) {}

double KickerPlant::update(double dt_s, double battery_v)
{
    const KickerParams &p = params_;
    double charge_current_a = 0.0;
    if (charge_enable_ && capacitor_v_ < p.max_voltage_v && battery_v > 1.0) {
        const double power_limited =
            p.charger_efficiency * p.charger_max_input_power_w / std::max(capacitor_v_, 1.0);
        charge_current_a = std::min(p.charger_max_current_a, power_limited);
    }
    const double leak_a = capacitor_v_ / p.leakage_resistance_ohm;
    const double battery_a = charge_current_a > 0.0 ? capacitor_v_ * charge_current_a /
                                                          (p.charger_efficiency * std::max(battery_v, 1.0))
                                                    : 0.0;
    capacitor_v_ = std::clamp(capacitor_v_ + dt_s * (charge_current_a - leak_a) / p.capacitance_f, 0.0,
                              std::max(p.max_voltage_v, capacitor_v_));
    return battery_a;
}

double KickerPlant::predicted_speed_m_s(KickKind type, double pulse_s, double capacitor_v) const
{
    const KickerParams &p = params_;
    const double t = std::clamp(pulse_s, 0.0, p.max_pulse_s);
    const double rc = p.coil_resistance_ohm * p.capacitance_f;
    const double energy = 0.5 * p.capacitance_f * capacitor_v * capacitor_v * (1.0 - std::exp(-2.0 * t / rc));
    const double eta = type == KickKind::Flat ? p.flat_efficiency : p.chip_efficiency;
    const double cap = type == KickKind::Flat ? p.max_flat_speed_m_s : p.max_chip_speed_m_s;
    return std::min(cap, std::sqrt(2.0 * eta * energy / p.ball_mass_kg));
}

KickResult KickerPlant::fire(KickKind type, double pulse_s)
{
    const KickerParams &p = params_;
    KickResult r;
    const double t = std::clamp(pulse_s, 0.0, p.max_pulse_s);
    const double rc = p.coil_resistance_ohm * p.capacitance_f;
    r.capacitor_before_v = capacitor_v_;
    r.ball_speed_m_s = predicted_speed_m_s(type, t, capacitor_v_);
    capacitor_v_ *= std::exp(-t / rc);
    r.capacitor_after_v = capacitor_v_;
    r.energy_drawn_j =
        0.5 * p.capacitance_f * (r.capacitor_before_v * r.capacitor_before_v - capacitor_v_ * capacitor_v_);
    return r;
}

} // namespace skuba::sim
