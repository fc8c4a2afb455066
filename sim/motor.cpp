#include "sim/motor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/commutation_table.hpp"

extern "C" {
#include "motor/pwm_gate.h"
}
#include "common/constants.hpp"

namespace skuba::sim {
namespace {

constexpr double kSectorRad = kPi / 3.0;
constexpr double kClockS = 1.0 / static_cast<double>(HAL_FPGA_CLOCK_HZ);
constexpr double kPwmPeriodS = static_cast<double>(HAL_PWM_PERIOD_CLOCKS) * kClockS;
constexpr double kCurrentEpsA = 1e-9;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Encoder lines (B << 1) | A at position 0, 1, 2, 3 mod 4: A leads B going forward.
constexpr std::uint8_t kEncoderLineState[4] = {0u, 1u, 3u, 2u};
constexpr std::int64_t kMaxEncoderSteps = 1 << 20;

// The firmware's commutation model (commutation_lookup) for every hall state and drive,
// evaluated once: the power stage asks for it at every interval of every motor.
struct CommutationCache {
    CommutationStep step[8][3];
    CommutationCache()
    {
        for (unsigned h = 0; h < 8; ++h) {
            for (unsigned d = 0; d < 3; ++d) {
                step[h][d] = commutation(static_cast<std::uint8_t>(h), static_cast<hal_drive_t>(d));
            }
        }
    }
};
const CommutationCache kCommutation;

CommutationStep cached_commutation(std::uint8_t hall, hal_drive_t drive)
{
    const auto d = static_cast<unsigned>(drive);
    return d < 3u ? kCommutation.step[hall & 7u][d] : commutation(hall, drive);
}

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
      phase_ke_v_s_(0.5 / params.speed_constant_rad_s_per_v),
      tau_s_(phase_inductance_h_ / phase_resistance_ohm_), decay_over_(tau_s_)
{
    set_angle_rad(0.0);
}

void BldcMotor::set_command(const PowerStageCommand &command)
{
    command_ = command;
    command_.duty_clocks = std::min<std::uint16_t>(command.duty_clocks, HAL_PWM_PERIOD_CLOCKS);
}

// Switch level: the PWM'd leg's schedule for the present duty and dead-time, recomputed
// only when they change (the firmware writes them every tick, mostly unchanged).
void BldcMotor::refresh_pwm_schedule()
{
    if (pwm_schedule_valid_ && pwm_schedule_duty_ == command_.duty_clocks &&
        pwm_schedule_deadtime_ == command_.deadtime_clocks) {
        return;
    }
    const PwmLegSchedule s = pwm_leg_schedule(command_.duty_clocks, command_.deadtime_clocks);
    pwm_bounds_s_ = {static_cast<double>(s.high_begin) * kClockS, static_cast<double>(s.high_end) * kClockS,
                     static_cast<double>(s.low_begin) * kClockS, static_cast<double>(s.low_end) * kClockS};
    pwm_schedule_duty_ = command_.duty_clocks;
    pwm_schedule_deadtime_ = command_.deadtime_clocks;
    pwm_schedule_valid_ = true;
}

void BldcMotor::set_angle_rad(double angle)
{
    angle_rad_ = angle;
    const double theta_e = wrap_two_pi(params_.pole_pairs * angle + params_.hall_offset_rad);
    sector_ = std::min(5, static_cast<int>(theta_e / kSectorRad));
    sector_angle_rad_ = std::clamp(theta_e - sector_ * kSectorRad, 0.0, kSectorRad);
    update_hall();
    // A teleport: the decoder restarts at the lines' new position, its count preset to it.
    encoder_lines_ = encoder_line_position();
    quadrature_init(&quadrature_, kEncoderLineState[static_cast<std::size_t>(encoder_lines_ & 3)]);
    encoder_preset_ = static_cast<std::uint16_t>(static_cast<std::uint64_t>(encoder_lines_) & 0xFFFFu);
}

std::int64_t BldcMotor::encoder_line_position() const
{
    if (params_.encoder_counts_per_rev <= 0) {
        return 0;
    }
    return static_cast<std::int64_t>(std::floor(angle_rad_ / kTwoPi * params_.encoder_counts_per_rev));
}

// The encoder lines step through every state between the last position and the new one
// (the FPGA samples them at 30 MHz: no step is ever skipped); the decoder counts them.
// Every step but the last is a legal single-line step in one direction, which the decoder
// counts as +-1 each (firmware/motor/quadrature.h): those are counted at once, and the
// last goes through quadrature_step from the state before it, which leaves the decoder
// exactly as stepping it line by line would.
inline void BldcMotor::update_encoder_lines()
{
    const std::int64_t target = encoder_line_position();
    if (target == encoder_lines_) {
        return;
    }
    if (target - encoder_lines_ > kMaxEncoderSteps || encoder_lines_ - target > kMaxEncoderSteps) {
        set_angle_rad(angle_rad_); // no physical speed moves this far in one call
        return;
    }
    const std::int64_t dir = target > encoder_lines_ ? 1 : -1;
    const std::int64_t before_last = target - dir;
    if (before_last != encoder_lines_) {
        quadrature_.count = static_cast<std::uint16_t>(
            quadrature_.count +
            static_cast<std::uint16_t>(static_cast<std::uint64_t>(before_last - encoder_lines_)));
        quadrature_.state = kEncoderLineState[static_cast<std::size_t>(before_last & 3)];
    }
    encoder_lines_ = target;
    quadrature_step(&quadrature_, kEncoderLineState[static_cast<std::size_t>(target & 3)]);
}

double BldcMotor::electrical_angle_rad() const { return sector_ * kSectorRad + sector_angle_rad_; }

void BldcMotor::update_hall()
{
    hall_ =
        static_cast<std::uint8_t>((kHallOfSector[sector_] & ~hall_stuck_low_ & 7u) | (hall_stuck_high_ & 7u));
}

std::uint16_t BldcMotor::encoder_count() const
{
    return static_cast<std::uint16_t>(encoder_preset_ + quadrature_.count);
}

inline double BldcMotor::back_emf_shape(int phase, double theta_e) const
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

inline double BldcMotor::time_to_next_edge() const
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

inline void BldcMotor::cross_edge()
{
    if (speed_rad_s_ >= 0.0) {
        sector_ = (sector_ + 1) % 6;
        sector_angle_rad_ = 0.0;
    } else {
        sector_ = (sector_ + 5) % 6;
        sector_angle_rad_ = kSectorRad;
    }
    update_hall();
}

double BldcMotor::friction_torque_nm() const
{
    const double s = std::clamp(speed_rad_s_ / 1.0, -1.0, 1.0);
    return params_.friction_torque_nm * s + params_.viscous_friction_nm_s * speed_rad_s_;
}

// ---- advance(): the circuit over one call, interval by interval
//
// The parts are inline: they are used only here, once per interval.
//
// Between events the terminal conditions are fixed and the circuit is linear: each
// interval takes the power stage's legs (power_stage), adds the freewheel diodes of
// undriven phases that still carry current (conduct), solves the steady state the
// currents head to (solve_steady_state), cuts the interval at a diode's current zero
// (diode_turn_off_time), integrates the exact RL solution (integrate) and moves the
// rotor across a hall edge if one ends the interval (move_rotor).

struct BldcMotor::Terminals {
    bool driven[3] = {false, false, false};
    double v[3] = {0.0, 0.0, 0.0};               // terminal voltages against ground
    double supply_fraction[3] = {0.0, 0.0, 0.0}; // share of the phase current drawn from the supply
    double t_pwm_edge = kInf;                    // switch level: time to the next PWM edge
};

PwmLegSchedule pwm_leg_schedule(std::uint16_t duty_clocks, std::uint16_t deadtime_clocks)
{
    commutation_t c{};
    c.level[0] = PHASE_HIGH;
    c.level[1] = PHASE_LOW;
    c.level[2] = PHASE_FLOAT;
    c.high_phase = PHASE_A;
    c.low_phase = PHASE_B;
    c.float_phase = PHASE_C;
    c.valid = true;
    const pwm_gate_average_t a = pwm_gate_average(&c, duty_clocks, deadtime_clocks);
    const auto period = static_cast<std::uint16_t>(HAL_PWM_PERIOD_CLOCKS);
    const auto duty = std::min<std::uint16_t>(duty_clocks, period);
    const std::uint16_t hi = a.high_on_clocks[0];
    const std::uint16_t lo = a.low_on_clocks[0];
    PwmLegSchedule s{};
    s.high_end = hi == 0 ? std::min<std::uint16_t>(duty, static_cast<std::uint16_t>(period - lo)) : duty;
    s.high_begin = static_cast<std::uint16_t>(s.high_end - hi);
    s.low_end = period;
    s.low_begin = static_cast<std::uint16_t>(period - lo);
    return s;
}

// Coasting with no current and no driven leg: only the rotor angle moves, up to the
// next hall edge at most. Returns the time covered.
inline double BldcMotor::coast(double h, double t)
{
    const double t_edge = time_to_next_edge();
    const double hh = std::min(h, t_edge);
    angle_rad_ += speed_rad_s_ * hh;
    if (t_edge <= h) {
        cross_edge();
        hall_edges_.push_back({t + hh, hall()});
    } else {
        sector_angle_rad_ =
            std::clamp(sector_angle_rad_ + params_.pole_pairs * speed_rad_s_ * hh, 0.0, kSectorRad);
    }
    return hh;
}

// Switch level: the PWM'd leg's state at pwm_time_s_ (1 high switch on, -1 low switch
// on, 0 dead) and the time to its next edge (infinite at 0 % and 100 %).
inline int BldcMotor::pwm_leg_state(double *t_to_edge) const
{
    *t_to_edge = kInf;
    if (pwm_bounds_s_[1] - pwm_bounds_s_[0] >= kPwmPeriodS) {
        return 1;
    }
    if (pwm_bounds_s_[3] - pwm_bounds_s_[2] >= kPwmPeriodS) {
        return -1;
    }
    static constexpr int kStates[4] = {0, 1, 0, -1};
    for (int k = 0; k < 4; ++k) {
        if (pwm_time_s_ < pwm_bounds_s_[static_cast<std::size_t>(k)]) {
            *t_to_edge = pwm_bounds_s_[static_cast<std::size_t>(k)] - pwm_time_s_;
            return kStates[k];
        }
    }
    return -1;
}

// The legs the power stage drives now: the commutation step's low leg at ground, its
// high leg at duty x supply (averaged) or switched (switch level).
inline BldcMotor::Terminals BldcMotor::power_stage(double supply_v) const
{
    Terminals terms;
    const bool active = supply_connected_ && command_.drive != HAL_DRIVE_OFF;
    const CommutationStep step =
        active ? cached_commutation(hall(), command_.drive) : CommutationStep{kNoPhase, kNoPhase};
    if (step.high == kNoPhase || step.low == kNoPhase) {
        return terms;
    }
    terms.driven[step.low] = true;
    terms.v[step.low] = 0.0;
    if (mode_ == PwmMode::Averaged) {
        const double duty = static_cast<double>(command_.duty_clocks) / HAL_PWM_PERIOD_CLOCKS;
        terms.driven[step.high] = true;
        terms.v[step.high] = duty * supply_v;
        terms.supply_fraction[step.high] = duty;
        return terms;
    }
    const int leg = pwm_leg_state(&terms.t_pwm_edge);
    if (leg == 1) {
        terms.driven[step.high] = true;
        terms.v[step.high] = supply_v;
        terms.supply_fraction[step.high] = 1.0;
    } else if (leg == -1) {
        terms.driven[step.high] = true;
        terms.v[step.high] = 0.0;
    }
    return terms;
}

// Which phases conduct: the driven ones and any undriven one whose current still flows
// through a freewheel diode (into the motor from ground, out of it back to the supply).
// Returns their number.
inline int BldcMotor::conduct(Terminals &terms, bool conducting[3], double supply_v)
{
    const double vd = params_.diode_drop_v;
    int n = 0;
    for (int x = 0; x < 3; ++x) {
        conducting[x] = terms.driven[x] || std::fabs(current_a_[x]) > kCurrentEpsA;
        if (!terms.driven[x] && conducting[x]) {
            if (current_a_[x] > 0.0) {
                terms.v[x] = -vd;
            } else {
                terms.v[x] = supply_v + vd;
                terms.supply_fraction[x] = 1.0;
            }
        }
        if (!conducting[x]) {
            current_a_[x] = 0.0;
        }
        n += conducting[x] ? 1 : 0;
    }
    return n;
}

// The currents the conducting phases head to (star point from the three terminal
// equations, or the one loop of two phases). A single conducting phase is an open loop.
inline void BldcMotor::solve_steady_state(const Terminals &terms, const bool conducting[3], int &n,
                                          const double e[3], double i_inf[3], int &p, int &q)
{
    const double r = phase_resistance_ohm_;
    const double *v = terms.v;
    if (n == 3) {
        const double vn = (v[0] + v[1] + v[2] - e[0] - e[1] - e[2]) / 3.0;
        for (int x = 0; x < 3; ++x) {
            i_inf[x] = (v[x] - vn - e[x]) / r;
        }
    } else if (n == 2) {
        p = -1;
        q = -1;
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
        current_a_ = {0.0, 0.0, 0.0};
        n = 0;
    }
}

// The earliest time a freewheeling phase's current, heading through zero, reaches it
// (its diode turns off); infinite if none does.
inline double BldcMotor::diode_turn_off_time(const Terminals &terms, const bool conducting[3],
                                             const double i_inf[3], int *zero_phase) const
{
    const double tau = tau_s_;
    double t_zero = kInf;
    *zero_phase = -1;
    for (int x = 0; x < 3; ++x) {
        if (conducting[x] && !terms.driven[x] && current_a_[x] * i_inf[x] < 0.0) {
            const double tz = tau * std::log((current_a_[x] - i_inf[x]) / -i_inf[x]);
            if (tz < t_zero) {
                t_zero = tz;
                *zero_phase = x;
            }
        }
    }
    return t_zero;
}

// The exact RL solution over h: the currents and the integrals of torque and supply current.
//
// Two conducting phases p < q carry one loop current: i_q = -i_p and i_inf[q] = -i_inf[p]
// exactly (solve_steady_state), so q's integral and current are p's negated, bit for bit
// (IEEE rounding is symmetric in sign), and are not computed again; the sums take p's
// terms, then q's, as the loop over the phases does.
inline void BldcMotor::integrate(double h, double decay, int n, int p, int q, const bool conducting[3],
                                 const double i_inf[3], const double shape[3],
                                 const double supply_fraction[3], double &torque_integral,
                                 double &supply_charge)
{
    const double tau = tau_s_;
    if (n == 2) {
        const double i0 = current_a_[p];
        const double integral = i_inf[p] * h + (i0 - i_inf[p]) * tau * (1.0 - decay);
        torque_integral += phase_ke_v_s_ * shape[p] * integral;
        supply_charge += supply_fraction[p] * integral;
        torque_integral += phase_ke_v_s_ * shape[q] * -integral;
        supply_charge += supply_fraction[q] * -integral;
        const double i = i_inf[p] + (i0 - i_inf[p]) * decay;
        current_a_[p] = i;
        current_a_[q] = -i;
        return;
    }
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
}

// A diode turned off: its phase stops conducting; the other two keep one loop current.
inline void BldcMotor::end_diode_conduction(int n, int zero_phase)
{
    if (n == 2) {
        current_a_ = {0.0, 0.0, 0.0};
        return;
    }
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

// The rotor turns by speed x h; a hall edge at the interval's end changes the sector.
inline void BldcMotor::move_rotor(double h, double t, bool edge_event)
{
    angle_rad_ += speed_rad_s_ * h;
    if (edge_event) {
        cross_edge();
        hall_edges_.push_back({t + h, hall()});
    } else {
        sector_angle_rad_ =
            std::clamp(sector_angle_rad_ + params_.pole_pairs * speed_rad_s_ * h, 0.0, kSectorRad);
    }
    if (mode_ == PwmMode::SwitchLevel) {
        pwm_time_s_ += h;
        if (pwm_time_s_ >= kPwmPeriodS - 1e-15) {
            pwm_time_s_ = 0.0;
        }
    }
}

// The common interval in averaged mode: the commutation step drives two legs and the third
// phase carries no current, so one loop current flows through the two driven phases and no
// diode can turn off. The same arithmetic, in the same order, as the general interval
// (power_stage, conduct, solve_steady_state, integrate with two phases, move_rotor), without
// its tests of every phase. Returns false, having changed nothing, where it does not apply.
inline bool BldcMotor::two_phase_interval(double &h, double t, double we, double supply_v,
                                          double &torque_integral, double &supply_charge)
{
    const CommutationStep step = cached_commutation(hall_, command_.drive);
    if (step.high == kNoPhase || step.low == kNoPhase || step.high == step.low) {
        return false;
    }
    const int undriven = 3 - step.high - step.low;
    if (std::fabs(current_a_[undriven]) > kCurrentEpsA) {
        return false;
    }
    current_a_[undriven] = 0.0;
    const double duty = static_cast<double>(command_.duty_clocks) / HAL_PWM_PERIOD_CLOCKS;
    double v[3];
    double supply_fraction[3];
    v[step.low] = 0.0;
    v[step.high] = duty * supply_v;
    supply_fraction[step.low] = 0.0;
    supply_fraction[step.high] = duty;

    const double t_edge = time_to_next_edge();
    h = std::min(h, t_edge);
    const int p = std::min(step.high, step.low);
    const int q = std::max(step.high, step.low);
    const double theta_mid = electrical_angle_rad() + 0.5 * we * h;
    const double shape_p = back_emf_shape(p, theta_mid);
    const double shape_q = back_emf_shape(q, theta_mid);
    const double e_p = phase_ke_v_s_ * speed_rad_s_ * shape_p;
    const double e_q = phase_ke_v_s_ * speed_rad_s_ * shape_q;
    const double i0 = 0.5 * (current_a_[p] - current_a_[q]);
    const double i_inf = (v[p] - v[q] - e_p + e_q) / (2.0 * phase_resistance_ohm_);

    const double tau = tau_s_;
    const double decay = decay_over_(h);
    const double integral = i_inf * h + (i0 - i_inf) * tau * (1.0 - decay);
    torque_integral += phase_ke_v_s_ * shape_p * integral;
    supply_charge += supply_fraction[p] * integral;
    torque_integral += phase_ke_v_s_ * shape_q * -integral;
    supply_charge += supply_fraction[q] * -integral;
    const double i = i_inf + (i0 - i_inf) * decay;
    current_a_[p] = i;
    current_a_[q] = -i;
    move_rotor(h, t, t_edge <= h);
    return true;
}

MotorStepResult BldcMotor::advance(double dt_s, double supply_v)
{
    MotorStepResult result;
    hall_edges_.clear();
    if (dt_s <= 0.0) {
        return result;
    }
    const double we = params_.pole_pairs * speed_rad_s_;
    double torque_integral = 0.0;
    double supply_charge = 0.0;
    double t = 0.0;
    if (mode_ == PwmMode::SwitchLevel) {
        refresh_pwm_schedule();
    }

    for (int guard = 0; t < dt_s && guard < 1000000; ++guard) {
        double h = dt_s - t;
        const bool active = supply_connected_ && command_.drive != HAL_DRIVE_OFF;
        if (!active && current_a_[0] == 0.0 && current_a_[1] == 0.0 && current_a_[2] == 0.0) {
            t += coast(h, t);
            continue;
        }
        if (active && mode_ == PwmMode::Averaged &&
            two_phase_interval(h, t, we, supply_v, torque_integral, supply_charge)) {
            t += h;
            continue;
        }
        Terminals terms = power_stage(supply_v);
        bool conducting[3];
        int n = conduct(terms, conducting, supply_v);

        const double t_edge = time_to_next_edge();
        h = std::min({h, t_edge, terms.t_pwm_edge});

        // The back-EMF of the conducting phases (nothing reads the others').
        const double theta_mid = electrical_angle_rad() + 0.5 * we * h;
        double shape[3] = {0.0, 0.0, 0.0};
        double e[3] = {0.0, 0.0, 0.0};
        for (int x = 0; x < 3; ++x) {
            if (conducting[x]) {
                shape[x] = back_emf_shape(x, theta_mid);
                e[x] = phase_ke_v_s_ * speed_rad_s_ * shape[x];
            }
        }
        double i_inf[3] = {0.0, 0.0, 0.0};
        int p = -1;
        int q = -1;
        solve_steady_state(terms, conducting, n, e, i_inf, p, q);
        if (n == 0) {
            for (int x = 0; x < 3; ++x) {
                conducting[x] = false;
            }
        }

        int zero_phase = -1;
        const double t_zero = diode_turn_off_time(terms, conducting, i_inf, &zero_phase);
        bool zero_event = false;
        if (t_zero < h) {
            h = std::max(t_zero, 0.0);
            zero_event = true;
        }
        const bool edge_event = !zero_event && t_edge <= h;

        if (n > 0) {
            integrate(h, decay_over_(h), n, p, q, conducting, i_inf, shape, terms.supply_fraction,
                      torque_integral, supply_charge);
        }
        if (zero_event) {
            end_diode_conduction(n, zero_phase);
        }
        move_rotor(h, t, edge_event);
        t += h;
    }
    update_encoder_lines();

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
