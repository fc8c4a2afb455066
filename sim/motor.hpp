// Brushless DC motor at the electrical level: a star-connected three-phase winding with
// phase resistance and inductance, trapezoidal back-EMF, a six-step power stage (averaged
// over the PWM period, or switch by switch with dead-time), freewheel diodes, hall
// sensors and an optional quadrature encoder. See docs/simulator.md, "Motors".
//
// Integration: the circuit is linear between events, so each interval is advanced with
// the exact exponential solution of the RL circuit (back-EMF frozen at the interval's
// mid-point angle). Events split the step: hall edges (commutation), a freewheeling
// phase's current reaching zero (diode turns off) and, in switch-level mode, PWM edges.
// A step of any length is therefore accurate; the speed is held constant over a call
// to advance() and the mechanics are integrated by the caller (or by step_with_load()).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "motor/quadrature.h"
#include "sim/decay.hpp"
#include "skuba/hal.h"

namespace skuba::sim {

struct MotorParams {
    double terminal_resistance_ohm;    // R between two terminals (2 phases in series)
    double terminal_inductance_h;      // L between two terminals
    double speed_constant_rad_s_per_v; // kn (SI); torque constant km = 1 / kn
    int pole_pairs;
    double rotor_inertia_kg_m2;
    double friction_torque_nm;    // Coulomb part of the no-load friction
    double viscous_friction_nm_s; // viscous part
    int encoder_counts_per_rev;   // 0: no encoder
    double diode_drop_v;          // freewheel diode forward voltage
    double hall_offset_rad;       // electrical angle at mechanical angle 0

    double torque_constant_nm_per_a() const { return 1.0 / speed_constant_rad_s_per_v; }
};

// Maxon EC 45 flat 30 W, 12 V winding (part 200142, Hall sensors), with the E4P encoder.
MotorParams ec45_flat_30w();
// Maxon EC 16 15 W class dribbler motor: an assumed winding, the same values as the
// firmware's motor_channel_default_dribbler; no authoritative data sheet was found
// (docs/simulator.md, "Parameters").
MotorParams ec16_15w();

enum class PwmMode { Averaged, SwitchLevel };

// What the power stage is told: the HAL's drive and duty (clocks of HAL_PWM_PERIOD_CLOCKS).
struct PowerStageCommand {
    hal_drive_t drive = HAL_DRIVE_OFF;
    std::uint16_t duty_clocks = 0;
    std::uint16_t deadtime_clocks = HAL_DEADTIME_DEFAULT_CLOCKS;
};

// Averages over one advance() call.
struct MotorStepResult {
    double torque_nm = 0.0;        // electromagnetic torque (before friction)
    double torque_current_a = 0.0; // torque / km: the current a sensor of the active pair sees
    double supply_current_a = 0.0; // drawn from the supply (negative: regeneration)
};

// A hall edge inside one advance() call: when (from the call's start) and the new state.
struct HallEdge {
    double time_s;
    std::uint8_t hall;
};

// Where the switches of a PWM'd (PHASE_HIGH) leg are on within one PWM period, in clocks
// from the counter's wrap, in the steady state of the FPGA's gate logic: the firmware's
// reference model (firmware/motor/pwm_gate.h, pwm_gate_average) gives how long each switch
// is on; both turn off at once on their PWM edge (the high switch at the duty, the low
// switch at the wrap), so each interval ends there. Outside both the leg is dead (both
// switches off, the current in a body diode). high_begin <= high_end <= low_begin.
struct PwmLegSchedule {
    std::uint16_t high_begin;
    std::uint16_t high_end;
    std::uint16_t low_begin;
    std::uint16_t low_end;
};
PwmLegSchedule pwm_leg_schedule(std::uint16_t duty_clocks, std::uint16_t deadtime_clocks);

class BldcMotor {
public:
    explicit BldcMotor(const MotorParams &params, PwmMode mode = PwmMode::Averaged);

    const MotorParams &params() const { return params_; }
    void set_pwm_mode(PwmMode mode) { mode_ = mode; }
    PwmMode pwm_mode() const { return mode_; }

    void set_command(const PowerStageCommand &command);
    const PowerStageCommand &command() const { return command_; }
    // Supply disconnected (blown fuse): the stage behaves as if every gate were off.
    void set_supply_connected(bool connected) { supply_connected_ = connected; }

    // Advances the circuit by dt_s with the shaft speed held at speed_rad_s(), from a
    // supply at supply_v. The angle advances by speed * dt.
    MotorStepResult advance(double dt_s, double supply_v);

    // Standalone motor: advance() then integrates the rotor
    //   (J + extra) dw/dt = torque - friction - load_torque_nm.
    MotorStepResult step_with_load(double dt_s, double supply_v, double load_torque_nm,
                                   double extra_inertia_kg_m2 = 0.0);

    // Friction torque opposing motion at the present speed (smoothed through zero).
    double friction_torque_nm() const;

    double speed_rad_s() const { return speed_rad_s_; }
    void set_speed_rad_s(double speed) { speed_rad_s_ = speed; }
    double angle_rad() const { return angle_rad_; }
    void set_angle_rad(double angle);
    double electrical_angle_rad() const;

    // The hall lines as the FPGA sees them: the sector's state with any failed line
    // stuck low or high (set_hall_fault). The power stage commutates from these.
    std::uint8_t hall() const { return hall_; }
    // A hall sensor failure: bits of stuck_low read 0, bits of stuck_high read 1.
    void set_hall_fault(std::uint8_t stuck_low, std::uint8_t stuck_high)
    {
        hall_stuck_low_ = stuck_low;
        hall_stuck_high_ = stuck_high;
        update_hall();
    }
    // Every hall edge of the latest advance() call, in order, with its exact time: what
    // the FPGA's edge-capture core timestamps (at most a few per physics step).
    const std::vector<HallEdge> &last_hall_edges() const { return hall_edges_; }
    std::uint16_t encoder_count() const;
    std::array<double, 3> phase_currents_a() const { return current_a_; }
    // Instantaneous torque-producing current (A): the electromagnetic torque / km.
    double torque_current_a() const;
    double torque_nm() const;

private:
    struct Terminals; // per-interval terminal conditions
    struct Interval;  // one interval of the piecewise-linear circuit
    double back_emf_shape(int phase, double theta_e) const;
    double time_to_next_edge() const;
    void cross_edge();
    // The parts of advance(), in order of use within one interval.
    double coast(double h, double t);
    Terminals power_stage(double supply_v) const;
    int pwm_leg_state(double *t_to_edge) const;
    int conduct(Terminals &terms, bool conducting[3], double supply_v);
    void solve_steady_state(const Terminals &terms, const bool conducting[3], int &n, const double e[3],
                            double i_inf[3], int &p, int &q);
    double diode_turn_off_time(const Terminals &terms, const bool conducting[3], const double i_inf[3],
                               int *zero_phase) const;
    void integrate(double h, double decay, int n, int p, int q, const bool conducting[3],
                   const double i_inf[3], const double shape[3], const double supply_fraction[3],
                   double &torque_integral, double &supply_charge);
    void end_diode_conduction(int n, int zero_phase);
    void update_hall();
    void move_rotor(double h, double t, bool edge_event);
    bool two_phase_interval(double &h, double t, double we, double supply_v, double &torque_integral,
                            double &supply_charge);
    void update_encoder_lines();
    void refresh_pwm_schedule();
    std::int64_t encoder_line_position() const;

    MotorParams params_;
    PwmMode mode_;
    PowerStageCommand command_;
    bool supply_connected_ = true;

    double phase_resistance_ohm_;
    double phase_inductance_h_;
    double phase_ke_v_s_; // per-phase back-EMF constant at shape 1, V / (rad/s)
    double tau_s_;        // L / R of a phase
    // The circuit's exp(-h / tau) over an interval h: a whole step without an event (most
    // of them) is one of the two step lengths.
    DecayOverInterval decay_over_;

    std::array<double, 3> current_a_{};
    double speed_rad_s_ = 0.0;
    double angle_rad_ = 0.0;               // mechanical, unbounded
    int sector_ = 0;                       // 0..5
    double sector_angle_rad_ = 0.0;        // electrical angle inside the sector, 0..pi/3
    double pwm_time_s_ = 0.0;              // position inside the PWM period (switch level)
    std::array<double, 4> pwm_bounds_s_{}; // ends of dead, high, dead, low (pwm_leg_schedule)
    bool pwm_schedule_valid_ = false;
    std::uint16_t pwm_schedule_duty_ = 0;
    std::uint16_t pwm_schedule_deadtime_ = 0;
    // Encoder: the lines' position in counts (from the angle) and the FPGA's decoder
    // (firmware/motor/quadrature.h) fed every line transition; a teleport (set_angle_rad)
    // presets the decoder's count to the new position.
    std::int64_t encoder_lines_ = 0;
    quadrature_t quadrature_{};
    std::uint16_t encoder_preset_ = 0;
    std::vector<HallEdge> hall_edges_;
    std::uint8_t hall_stuck_low_ = 0;
    std::uint8_t hall_stuck_high_ = 0;
    std::uint8_t hall_ = 0; // hall() of the present sector and faults, kept by update_hall()
};

} // namespace skuba::sim
