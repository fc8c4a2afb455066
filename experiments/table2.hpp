// The paper's Table 2 experiment (section 3.4), firmware in the loop: a robot is sent a
// trapezoidal body-velocity profile along its own x axis as 60 Hz radio commands, open
// loop (no vision feedback), on one of the three carpets, with one of the three wheel
// controllers. A run reports where it ended, how far it strayed from the ideal straight
// path, and how well the wheels tracked their set-points while accelerating, cruising and
// braking; it can keep the time series for the figures (docs/experiments.md).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

extern "C" {
#include "app/robot.h"
}

namespace skuba::experiments {

struct Table2Case {
    int number;
    double theta0_deg; // initial heading
    double cruise_m_s; // along the robot's x axis
    double accel_m_s2; // and the braking deceleration
};

// Paper, Table 2.
inline constexpr std::array<Table2Case, 4> kTable2Cases = {
    {{1, 90.0, 2.0, 3.0}, {2, 90.0, 1.5, 2.0}, {3, 45.0, 0.8, 1.0}, {4, 0.0, 0.8, 1.0}}};

enum class WheelController { VelocityPi, TorquePiEq11, TorquePiExact };
inline constexpr std::array<WheelController, 3> kControllers = {
    WheelController::VelocityPi, WheelController::TorquePiEq11, WheelController::TorquePiExact};
const char *controller_name(WheelController c); // "velocity", "torque_eq11", "torque_exact"
bool parse_controller(const std::string &name, WheelController *out);

// The firmware configuration of a controller: the robot's defaults with the wheel loop
// and torque-to-duty form selected. The gains are the firmware's, tuned once (on carpet 1,
// docs/experiments.md) and used unchanged on every carpet.
void configure_controller(robot_config_t &cfg, WheelController c);

// A symmetric trapezoid from rest to rest over `distance_m`.
struct Trapezoid {
    double v, a, d;
    double ta() const { return v / a; }
    double tc() const { return (d - v * v / a) / v; }
    double total() const { return 2.0 * ta() + tc(); }
    double position(double t) const;
    double velocity(double t) const;
};

struct Table2Options {
    double distance_m = 3.0; // along the robot's x axis
    double start_s = 0.2;    // zero commands first: the robot arms, wheels held
    double settle_s = 0.6;   // zero commands after the profile: the robot stops
    std::uint64_t seed = 1;
    bool keep_trace = false;
    int trace_every_ticks = 6; // 100 Hz
};

struct Table2Sample {
    double t_s;          // since the profile began
    double x_m, y_m;     // field frame
    double theta_rad;
    double along_m;      // along the ideal path, from the start
    double across_m;     // left of the ideal path
    std::array<double, 4> wheel_set_rad_s; // the firmware's set-point (its kinematics of the received command)
    std::array<double, 4> wheel_rad_s;     // the plant's wheel speed
};

// Wheel speed tracking error, RMS over the wheels and the phase's samples, rad/s.
struct PhaseErrors {
    double accelerating = 0.0;
    double cruising = 0.0;
    double braking = 0.0;
};

struct Table2Result {
    Table2Case c{};
    int carpet = 0;
    WheelController controller = WheelController::VelocityPi;
    double along_m = 0.0;              // travelled along the intended direction
    double final_position_error_m = 0.0; // from the intended end point
    double final_heading_error_rad = 0.0;
    double path_rms_m = 0.0;           // cross-track distance from the ideal line, RMS over the run
    double path_max_m = 0.0;           // and its maximum
    double end_speed_m_s = 0.0;
    PhaseErrors wheel_error_rad_s;     // RMS set-point - speed
    double field_margin_m = 0.0;       // least distance of the centre to the field lines
    double max_slip_m_s = 0.0;         // largest rim slip of any wheel
    std::vector<Table2Sample> trace;   // if keep_trace
};

// Runs one case. Deterministic for given arguments.
Table2Result run_table2(const Table2Case &c, int carpet, WheelController controller,
                        const Table2Options &options = {});

// The slip ratio of a wheel cruising on `carpet`: its force carries the wheel's rolling
// resistance and its rollers' drag, at most (c_rr + c_roller) N, and the rubber creeps by
// F / (C_kappa N). With the wheels' rim travel held by the speed loops, the robot falls
// short of the commanded distance by about this fraction (docs/simulator.md, "Carpets").
double cruise_creep_ratio(int carpet);

// CSV header and row of a result (no trace).
std::string table2_csv_header();
std::string table2_csv_row(const Table2Result &r);

} // namespace skuba::experiments
