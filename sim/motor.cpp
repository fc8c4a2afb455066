#include "sim/motor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/commutation_table.hpp"
#include "common/constants.hpp"

namespace skuba::sim {
namespace {

constexpr double kSectorRad = kPi / 3.0;
constexpr double kClockS = 1.0 / static_cast<double>(HAL_FPGA_CLOCK_HZ);
constexpr double kPwmPeriodS = static_cast<double>(HAL_PWM_PERIOD_CLOCKS) * kClockS;
constexpr double kCurrentEpsA = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();

double rpm_per_v_to_si(double rpm_per_v) { return rpm_per_v * kTwoPi / 60.0; }

double wrap_two_pi(double a)
{
    a = std::fmod(a, kTwoPi);
    return a < 0.0 ? a + kTwoPi : a;
}

} // namespace

MotorParams ec45_flat_30w()
{
    MotorParams p{};
    p.terminal_resistance_ohm = 1.2;                       // Maxon 200142: 12 V / 10 A starting current
    p.terminal_inductance_h = 0.56e-3;                     // Maxon 200142 terminal inductance
    p.speed_constant_rad_s_per_v = rpm_per_v_to_si(374.0); // 374 rpm/V (Table 1 implies it)
    p.pole_pairs = 8;
    p.rotor_inertia_kg_m2 = 92.5e-7; // 92.5 g cm^2
    // No-load current 144 mA at 4380 rpm: 3.7 mN m of friction, split Coulomb/viscous.
    p.friction_torque_nm = 2.0e-3;
    p.viscous_friction_nm_s = 1.7e-3 / 458.7;
    p.encoder_counts_per_rev = 1440; // US Digital E4P, 360 lines x 4
    p.diode_drop_v = 0.7;
    p.hall_offset_rad = 0.0;
    return p;
}

MotorParams ec16_15w()
{
    MotorParams p{};
    p.terminal_resistance_ohm = 3.4; // assumed: stall 4.4 A at 14.8 V
    p.terminal_inductance_h = 0.20e-3;
    p.speed_constant_rad_s_per_v = rpm_per_v_to_si(950.0); // ~14000 rpm no-load at 14.8 V
    p.pole_pairs = 1;
    p.rotor_inertia_kg_m2 = 0.85e-7; // 0.85 g cm^2
    p.friction_torque_nm = 0.3e-3;
    p.viscous_friction_nm_s = 0.2e-3 / 1470.0;
    p.encoder_counts_per_rev = 0;
    p.diode_drop_v = 0.7;
    p.hall_offset_rad = 0.0;
    return p;
}

BldcMotor::BldcMotor(const MotorParams &params, PwmMode mode)
    : params_(params), mode_(mode), phase_resistance_ohm_(params.terminal_resistance_ohm / 2.0),
      phase_inductance_h_(params.terminal_inductance_h / 2.0),
      // Two phases in series on their flat tops give the line back-EMF speed / kn.
      phase_ke_v_s_(0.5 / params.speed_constant_rad_s_per_v)
{
    set_angle_rad(0.0);
}

void BldcMotor::set_command(const PowerStageCommand &command)
{
    command_ = command;
    command_.duty_clocks = std::min<std::uint16_t>(command.duty_clocks, HAL_PWM_PERIOD_CLOCKS);
}

void BldcMotor::set_angle_rad(double angle)
{
    angle_rad_ = angle;
    const double theta_e = wrap_two_pi(params_.pole_pairs * angle + params_.hall_offset_rad);
    sector_ = std::min(5, static_cast<int>(theta_e / kSectorRad));
    sector_angle_rad_ = std::clamp(theta_e - sector_ * kSectorRad, 0.0, kSectorRad);
}

double BldcMotor::electrical_angle_rad() const { return sector_ * kSectorRad + sector_angle_rad_; }

std::uint8_t BldcMotor::hall() const
{
    return static_cast<std::uint8_t>((kHallOfSector[sector_] & ~hall_stuck_low_ & 7u) |
                                     (hall_stuck_high_ & 7u));
}

std::uint16_t BldcMotor::encoder_count() const
{
    if (params_.encoder_counts_per_rev <= 0) {
        return 0;
    }
    const double counts = std::floor(angle_rad_ / kTwoPi * params_.encoder_counts_per_rev);
    const auto c = static_cast<std::int64_t>(counts);
    return static_cast<std::uint16_t>(static_cast<std::uint64_t>(c) & 0xFFFFu);
}

double BldcMotor::back_emf_shape(int phase, double theta_e) const
{
    // theta_e is within [0, 2 pi] (+ half a sector at most): no fmod needed.
    double x = theta_e - phase * (kTwoPi / 3.0);
    x = x < 0.0 ? x + kTwoPi : (x >= kTwoPi ? x - kTwoPi : x);
    if (x < 2.0 * kSectorRad) {
        return 1.0;
    }
    if (x < 3.0 * kSectorRad) {
        return 1.0 - 2.0 * (x - 2.0 * kSectorRad) / kSectorRad;
    }
    if (x < 5.0 * kSectorRad) {
        return -1.0;
    }
    return -1.0 + 2.0 * (x - 5.0 * kSectorRad) / kSectorRad;
}

double BldcMotor::torque_nm() const
{
    const double theta = electrical_angle_rad();
    double t = 0.0;
    for (int x = 0; x < 3; ++x) {
        t += phase_ke_v_s_ * back_emf_shape(x, theta) * current_a_[x];
    }
    return t;
}

double BldcMotor::torque_current_a() const { return torque_nm() * params_.speed_constant_rad_s_per_v; }

double BldcMotor::time_to_next_edge() const
{
    const double we = params_.pole_pairs * speed_rad_s_;
    if (we > 0.0) {
        return (kSectorRad - sector_angle_rad_) / we;
    }
    if (we < 0.0) {
        return sector_angle_rad_ / -we;
    }
    return kInf;
}

void BldcMotor::cross_edge()
{
    if (speed_rad_s_ >= 0.0) {
        sector_ = (sector_ + 1) % 6;
        sector_angle_rad_ = 0.0;
    } else {
        sector_ = (sector_ + 5) % 6;
        sector_angle_rad_ = kSectorRad;
    }
}

double BldcMotor::friction_torque_nm() const
{
    const double s = std::clamp(speed_rad_s_ / 1.0, -1.0, 1.0);
    return params_.friction_torque_nm * s + params_.viscous_friction_nm_s * speed_rad_s_;
}

MotorStepResult BldcMotor::advance(double dt_s, double supply_v)
{
    MotorStepResult result;
    hall_edges_.clear();
    if (dt_s <= 0.0) {
        return result;
    }
    const double r = phase_resistance_ohm_;
    const double tau = phase_inductance_h_ / phase_resistance_ohm_;
    const double we = params_.pole_pairs * speed_rad_s_;
    const double duty = static_cast<double>(command_.duty_clocks) / HAL_PWM_PERIOD_CLOCKS;
    const double vd = params_.diode_drop_v;
    double torque_integral = 0.0;
    double supply_charge = 0.0;
    double t = 0.0;

    for (int guard = 0; t < dt_s && guard < 1000000; ++guard) {
        double h = dt_s - t;
        bool driven[3] = {false, false, false};
        double v[3] = {0.0, 0.0, 0.0};
        double supply_fraction[3] = {0.0, 0.0, 0.0};

        const bool active = supply_connected_ && command_.drive != HAL_DRIVE_OFF;
        if (!active && current_a_[0] == 0.0 && current_a_[1] == 0.0 && current_a_[2] == 0.0) {
            // Coasting with no current: only the rotor angle moves.
            const double t_edge = time_to_next_edge();
            const double hh = std::min(h, t_edge);
            angle_rad_ += speed_rad_s_ * hh;
            if (t_edge <= h) {
                cross_edge();
                hall_edges_.push_back({t + hh, hall()});
            } else {
                sector_angle_rad_ = std::clamp(sector_angle_rad_ + we * hh, 0.0, kSectorRad);
            }
            t += hh;
            continue;
        }
        const CommutationStep step =
            active ? commutation(hall(), command_.drive) : CommutationStep{kNoPhase, kNoPhase};
        double t_pwm_edge = kInf;
        if (step.high != kNoPhase && step.low != kNoPhase) {
            driven[step.low] = true;
            v[step.low] = 0.0;
            if (mode_ == PwmMode::Averaged) {
                driven[step.high] = true;
                v[step.high] = duty * supply_v;
                supply_fraction[step.high] = duty;
            } else {
                // Edge-aligned PWM of the high leg: [0,td) dead, [td,ton) high side on,
                // [ton, ton+td) dead, [ton+td, T) low side on. 0 % and 100 % have no edges.
                const double ton = duty * kPwmPeriodS;
                const double td = command_.deadtime_clocks * kClockS;
                int leg = 0; // 1 high on, -1 low on, 0 dead
                if (command_.duty_clocks >= HAL_PWM_PERIOD_CLOCKS) {
                    leg = 1;
                } else if (command_.duty_clocks == 0) {
                    leg = -1;
                } else {
                    const double bounds[4] = {td, std::max(ton, td), std::max(ton, td) + td, kPwmPeriodS};
                    const int states[4] = {0, 1, 0, -1};
                    for (int k = 0; k < 4; ++k) {
                        const double end = std::min(bounds[k], kPwmPeriodS);
                        if (pwm_time_s_ < end) {
                            leg = states[k];
                            t_pwm_edge = end - pwm_time_s_;
                            break;
                        }
                    }
                }
                if (leg == 1) {
                    driven[step.high] = true;
                    v[step.high] = supply_v;
                    supply_fraction[step.high] = 1.0;
                } else if (leg == -1) {
                    driven[step.high] = true;
                    v[step.high] = 0.0;
                }
            }
        }

        bool conducting[3];
        int n = 0;
        for (int x = 0; x < 3; ++x) {
            conducting[x] = driven[x] || std::fabs(current_a_[x]) > kCurrentEpsA;
            if (!driven[x] && conducting[x]) {
                // Freewheel diode: current into the motor comes from ground, current out
                // of the motor flows back to the supply.
                if (current_a_[x] > 0.0) {
                    v[x] = -vd;
                } else {
                    v[x] = supply_v + vd;
                    supply_fraction[x] = 1.0;
                }
            }
            if (!conducting[x]) {
                current_a_[x] = 0.0;
            }
            n += conducting[x] ? 1 : 0;
        }

        const double t_edge = time_to_next_edge();
        h = std::min({h, t_edge, t_pwm_edge});

        const double theta_mid = electrical_angle_rad() + 0.5 * we * h;
        double shape[3];
        double e[3];
        for (int x = 0; x < 3; ++x) {
            shape[x] = back_emf_shape(x, theta_mid);
            e[x] = phase_ke_v_s_ * speed_rad_s_ * shape[x];
        }

        double i_inf[3] = {0.0, 0.0, 0.0};
        if (n == 3) {
            const double vn = (v[0] + v[1] + v[2] - e[0] - e[1] - e[2]) / 3.0;
            for (int x = 0; x < 3; ++x) {
                i_inf[x] = (v[x] - vn - e[x]) / r;
            }
        } else if (n == 2) {
            int p = -1;
            int q = -1;
            for (int x = 0; x < 3; ++x) {
                if (conducting[x]) {
                    (p < 0 ? p : q) = x;
                }
            }
            const double loop = 0.5 * (current_a_[p] - current_a_[q]);
            current_a_[p] = loop;
            current_a_[q] = -loop;
            i_inf[p] = (v[p] - v[q] - e[p] + e[q]) / (2.0 * r);
            i_inf[q] = -i_inf[p];
        } else {
            // A single conducting phase cannot carry current: the loop is open.
            current_a_ = {0.0, 0.0, 0.0};
            for (bool &c : conducting) {
                c = false;
            }
            n = 0;
        }

        // A freewheeling phase whose current heads through zero: its diode turns off.
        double t_zero = kInf;
        int zero_phase = -1;
        for (int x = 0; x < 3; ++x) {
            if (conducting[x] && !driven[x] && current_a_[x] * i_inf[x] < 0.0) {
                const double tz = tau * std::log((current_a_[x] - i_inf[x]) / -i_inf[x]);
                if (tz < t_zero) {
                    t_zero = tz;
                    zero_phase = x;
                }
            }
        }
        bool zero_event = false;
        if (t_zero < h) {
            h = std::max(t_zero, 0.0);
            zero_event = true;
        }
        const bool edge_event = !zero_event && t_edge <= h;

        const double decay = std::exp(-h / tau);
        for (int x = 0; x < 3; ++x) {
            if (!conducting[x]) {
                continue;
            }
            const double i0 = current_a_[x];
            const double integral = i_inf[x] * h + (i0 - i_inf[x]) * tau * (1.0 - decay);
            torque_integral += phase_ke_v_s_ * shape[x] * integral;
            supply_charge += supply_fraction[x] * integral;
            current_a_[x] = i_inf[x] + (i0 - i_inf[x]) * decay;
        }
        if (zero_event) {
            if (n == 2) {
                current_a_ = {0.0, 0.0, 0.0};
            } else {
                current_a_[zero_phase] = 0.0;
                int p = -1;
                int q = -1;
                for (int x = 0; x < 3; ++x) {
                    if (x != zero_phase) {
                        (p < 0 ? p : q) = x;
                    }
                }
                const double loop = 0.5 * (current_a_[p] - current_a_[q]);
                current_a_[p] = loop;
                current_a_[q] = -loop;
            }
        }

        angle_rad_ += speed_rad_s_ * h;
        if (edge_event) {
            cross_edge();
            hall_edges_.push_back({t + h, hall()});
        } else {
            sector_angle_rad_ = std::clamp(sector_angle_rad_ + we * h, 0.0, kSectorRad);
        }
        if (mode_ == PwmMode::SwitchLevel) {
            pwm_time_s_ += h;
            if (pwm_time_s_ >= kPwmPeriodS - 1e-15) {
                pwm_time_s_ = 0.0;
            }
        }
        t += h;
    }

    result.torque_nm = torque_integral / dt_s;
    result.torque_current_a = result.torque_nm * params_.speed_constant_rad_s_per_v;
    result.supply_current_a = supply_charge / dt_s;
    return result;
}

MotorStepResult BldcMotor::step_with_load(double dt_s, double supply_v, double load_torque_nm,
                                          double extra_inertia_kg_m2)
{
    const MotorStepResult res = advance(dt_s, supply_v);
    const double inertia = params_.rotor_inertia_kg_m2 + extra_inertia_kg_m2;
    // Drive and load first, then Coulomb + viscous friction as an impulse that may stop
    // the rotor but never reverse it (stiction).
    const double w_free = speed_rad_s_ + dt_s * (res.torque_nm - load_torque_nm) / inertia;
    const double dw_friction =
        dt_s * (params_.friction_torque_nm + params_.viscous_friction_nm_s * std::fabs(w_free)) / inertia;
    if (std::fabs(w_free) <= dw_friction) {
        speed_rad_s_ = 0.0;
    } else {
        speed_rad_s_ = w_free - std::copysign(dw_friction, w_free);
    }
    return res;
}

} // namespace skuba::sim
