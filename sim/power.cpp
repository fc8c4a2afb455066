#include "sim/power.hpp"

#include <algorithm>
#include <cmath>

namespace skuba::sim {

Battery::Battery(const BatteryParams &params) : params_(params), soc_(params.initial_state_of_charge)
{
    terminal_v_ = open_circuit_v();
}

double Battery::open_circuit_v() const { return params_.cells * (3.2 + 1.0 * std::clamp(soc_, 0.0, 1.0)); }

double Battery::terminal_v_at(double current_a) const
{
    return std::max(0.0, open_circuit_v() - params_.internal_resistance_ohm * current_a);
}

void Battery::update(double current_a, double dt_s)
{
    load_current_a_ = current_a;
    soc_ = std::clamp(soc_ - current_a * dt_s / (3600.0 * params_.capacity_ah), 0.0, 1.0);
    terminal_v_ = terminal_v_at(current_a);
}

Fuse::Fuse(const FuseParams &params)
    : params_(params), tau_s_(params.melting_i2t_a2s / ((params.min_fusing_ratio * params.rated_current_a) *
                                                        (params.min_fusing_ratio * params.rated_current_a))),
      decay_over_(tau_s_)
{
}

void Fuse::update(double current_a, double dt_s)
{
    if (blown_) {
        return;
    }
    const double i2 = current_a * current_a;
    const double steady = i2 * tau_s_;
    heat_a2s_ = steady + (heat_a2s_ - steady) * decay_over_(dt_s);
    if (heat_a2s_ >= params_.melting_i2t_a2s) {
        blown_ = true;
    }
}

} // namespace skuba::sim
