// Table 2 of the paper on the three carpets: the robot-frame x velocity follows a
// trapezoid (accelerate, cruise, decelerate) sent as 60 Hz body-velocity commands, the
// firmware's wheel speed loops drive the simulated motors, and
//   - the robot travels the intended distance less the carpet's creep and stays on the field;
//   - in steady cruise, the logged wheel speeds and motor currents obey eq. 8,
//     tau = km i  against  (km/R) u - (km/(R kn)) phi_dot,  u = +-duty * Vbat,
//     with the plant's own motor parameters, battery voltage and the firmware's duty.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "common/constants.hpp"
#include "hil_rig.hpp"

namespace skuba::sim {
namespace {

struct Table2Case {
    int number;
    double theta0_deg;
    double cruise_m_s;
    double accel_m_s2;
};

// Paper, Table 2.
constexpr Table2Case kCases[] = {
    {1, 90.0, 2.0, 3.0}, {2, 90.0, 1.5, 2.0}, {3, 45.0, 0.8, 1.0}, {4, 0.0, 0.8, 1.0}};

constexpr double kDistanceM = 3.0; // along the robot's x axis
constexpr double kStartS = 0.2;    // zero commands first: the robot arms, wheels held
constexpr double kSettleS = 0.6;   // zero commands after the profile: the robot stops

// A symmetric trapezoid from rest to rest over kDistanceM.
struct Trapezoid {
    double v, a, d;
    double ta() const { return v / a; }
    double tc() const { return (d - v * v / a) / v; }
    double total() const { return 2.0 * ta() + tc(); }
    double position(double t) const
    {
        t = std::clamp(t, 0.0, total());
        const double t1 = ta(), t2 = ta() + tc();
        if (t <= t1) {
            return 0.5 * a * t * t;
        }
        if (t <= t2) {
            return 0.5 * a * t1 * t1 + v * (t - t1);
        }
        const double r = total() - t;
        return d - 0.5 * a * r * r;
    }
};

struct Eq8Sample {
    unsigned wheel;
    double tau_measured_nm; // km * i (the step's mean torque-producing current)
    double tau_eq8_nm;      // (km/R) u - (km/(R kn)) phi_dot
    double stall_nm;        // (km/R) Vbat
    double speed_rad_s;     // phi_dot
};

struct Param {
    Table2Case c;
    int carpet;
};

// What gtest (and so ctest) shows for a parameter.
void PrintTo(const Param &p, std::ostream *os)
{
    *os << "Table 2 case " << p.c.number << " on carpet " << p.carpet;
}

std::string param_name(const testing::TestParamInfo<Param> &info)
{
    const Param &p = info.param;
    char buf[128];
    std::snprintf(buf, sizeof buf, "Case%d_Theta%ddeg_Cruise%dmmPerS_Accel%dmmPerS2_Carpet%d", p.c.number,
                  static_cast<int>(p.c.theta0_deg), static_cast<int>(p.c.cruise_m_s * 1000.0),
                  static_cast<int>(p.c.accel_m_s2 * 1000.0), p.carpet);
    return buf;
}

class HilTable2 : public testing::TestWithParam<Param> {};

TEST_P(HilTable2,
       Travels3MetresLessTheCarpetsCreepOnTheFieldAndCruiseTorqueMeetsEq8Within1PercentOfStallOnAverage)
{
    const Param p = GetParam();
    SimulationConfig cfg = quiet_config(1, 0);
    cfg.world.carpet = p.carpet;
    HilRig rig(cfg);
    ASSERT_EQ(rig.world().carpet_index(), p.carpet);

    // Start so that the 3 m run ends as far from the walls as it started.
    const double th = p.c.theta0_deg * kPi / 180.0;
    const Eigen::Vector2d dir(std::cos(th), std::sin(th));
    const Eigen::Vector2d start = -0.5 * kDistanceM * dir;
    rig.place(Pose2d{start.x(), start.y(), th});

    const Trapezoid traj{p.c.cruise_m_s, p.c.accel_m_s2, kDistanceM};
    const double frame = 1.0 / 60.0;
    // The command of the frame starting at t is the mean velocity over that frame, so
    // the commanded displacement is the profile's distance exactly.
    rig.command = [&](double t) {
        ai::RadioCommand c;
        c.charge = false;
        const double tp = t - kStartS;
        c.vx_m_s = (traj.position(tp + frame) - traj.position(tp)) / frame;
        return std::optional<ai::RadioCommand>(c);
    };

    // Steady cruise: from 0.25 s after the cruise began (the speed loops have settled)
    // to its end; every physics step, each wheel.
    const double cruise_from = kStartS + traj.ta() + 0.25;
    const double cruise_to = kStartS + traj.ta() + traj.tc();
    ASSERT_GT(cruise_to - cruise_from, 0.25) << "too short a cruise for the eq. 8 check";
    std::vector<Eq8Sample> eq8;
    double worst_field_margin_m = 1e9;
    const FieldGeometry &field = rig.world().config().field;
    // The firmware's drive and duty, read from the HAL after each tick, with the tick's
    // time. A physics step ending at t ran with the command in force just before t: that
    // of the latest tick strictly before t (a tick at the same instant runs after it).
    struct Stamped {
        double t = -1.0;
        std::array<hal_drive_t, HAL_WHEEL_COUNT> drive{};
        std::array<std::uint16_t, HAL_WHEEL_COUNT> duty{};
    };
    Stamped latest, before_latest;
    rig.on_tick = [&](double t) {
        before_latest = latest;
        latest.t = t;
        for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
            latest.drive[w] = hal_sim_drive(&rig.fw().hal(), w);
            latest.duty[w] = rig.fw().hal().out.duty_clocks[w];
        }
        const RobotState s = rig.state();
        const double margin =
            std::min(field.length_m / 2.0 - std::abs(s.pose.x_m), field.width_m / 2.0 - std::abs(s.pose.y_m));
        worst_field_margin_m = std::min(worst_field_margin_m, margin);
    };
    // A step's motor electrics run at the speed and battery voltage left by the previous
    // step; its mean torque-producing current is motor_current_a after it.
    std::array<double, HAL_WHEEL_COUNT> speed_prev{};
    double vbat_prev = rig.plant().battery().terminal_v();
    rig.on_physics = [&](double t) {
        RobotPlant &plant = rig.plant();
        const Stamped &used = latest.t < t - 1e-9 ? latest : before_latest;
        for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
            if (t >= cruise_from && t <= cruise_to) {
                const MotorParams &mp = plant.motor(w).params();
                const double km = mp.torque_constant_nm_per_a();
                const double r = mp.terminal_resistance_ohm;
                const double kn = mp.speed_constant_rad_s_per_v;
                const double sign = used.drive[w] == HAL_DRIVE_FORWARD
                                        ? 1.0
                                        : (used.drive[w] == HAL_DRIVE_REVERSE ? -1.0 : 0.0);
                const double u = sign * used.duty[w] / double{HAL_PWM_PERIOD_CLOCKS} * vbat_prev;
                eq8.push_back({w, km * plant.motor_current_a(w), km / r * u - km / (r * kn) * speed_prev[w],
                               km / r * vbat_prev, speed_prev[w]});
            }
            speed_prev[w] = plant.motor(w).speed_rad_s();
        }
        vbat_prev = plant.battery().terminal_v();
    };

    rig.advance_to(kStartS + traj.total() + kSettleS);

    const RobotState end = rig.state();
    const Eigen::Vector2d moved = Eigen::Vector2d(end.pose.x_m, end.pose.y_m) - start;
    const double along = moved.dot(dir);
    const double across = dir.x() * moved.y() - dir.y() * moved.x();
    const double heading_change = std::remainder(end.pose.theta_rad - th, 2.0 * kPi);

    // Residuals relative to the stall torque; the deficit is the torque's shortfall below
    // eq. 8 in the direction of rotation.
    std::array<double, HAL_WHEEL_COUNT> mean_res{}, deficit{};
    std::array<int, HAL_WHEEL_COUNT> n{};
    double worst_res = 0.0, stall = 0.0;
    for (const Eq8Sample &e : eq8) {
        const double res = (e.tau_measured_nm - e.tau_eq8_nm) / e.stall_nm;
        mean_res[e.wheel] += res;
        deficit[e.wheel] -= e.speed_rad_s >= 0.0 ? res : -res;
        ++n[e.wheel];
        worst_res = std::max(worst_res, std::abs(res));
        stall += e.stall_nm;
    }
    stall /= static_cast<double>(std::max<std::size_t>(eq8.size(), 1));
    std::printf(
        "case %d carpet %d: moved %.4f m (along %.4f, across %.4f), heading change %.4f rad, field margin "
        "%.3f m, speed at the end %.4f m/s; eq. 8 over %zu wheel-steps, stall %.4f N m, worst |residual| "
        "%.4f of stall, mean deficit per wheel",
        p.c.number, p.carpet, moved.norm(), along, across, heading_change, worst_field_margin_m,
        std::hypot(end.velocity.vx_m_s, end.velocity.vy_m_s), eq8.size(), stall, worst_res);
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        ASSERT_GT(n[w], 100) << "wheel " << w;
        mean_res[w] /= n[w];
        deficit[w] /= n[w];
        std::printf(" %.4f", deficit[w]);
    }
    std::printf("\n");

    // Distance: the wheel speed loops integrate their error, so the wheels' rim travel
    // equals the commanded travel; the chassis departs from it by the rubber's creep, a
    // slip ratio F / (C_kappa N): cruising, F carries the rolling resistance and the
    // rollers' drag, at most (c_rr + c_roller) N (0.3 %, 0.7 %, 1.8 % on the three
    // carpets), plus the creep of the inertial force while accelerating and braking,
    // 10 mm per m/s^2 (the full matrix of controllers: test_hil_table2.cpp).
    const Carpet &cp = kCarpets[static_cast<std::size_t>(p.carpet)];
    const double creep = (cp.wheel_rolling_resistance + cp.roller_drag) / cp.slip_stiffness;
    EXPECT_GT(along, kDistanceM * (1.0 - creep) - 0.010 * p.c.accel_m_s2);
    EXPECT_LT(along, kDistanceM + 0.005);
    // Without vision feedback the path drifts sideways with the unequal creep of the
    // wheels (measured 0.24 m for case 1 on carpet 0, whose 3 m/s^2 takes the front
    // wheels, unloaded by the braking robot's pitch, close to their traction limit; up to
    // 0.11 m otherwise) and the heading by up to 0.066 rad.
    EXPECT_LT(std::abs(across), 0.1 * kDistanceM);
    EXPECT_LT(std::abs(heading_change), 0.1);
    EXPECT_GT(worst_field_margin_m, 0.09); // the whole robot (radius 90 mm) inside the field lines
    EXPECT_LT(std::hypot(end.velocity.vx_m_s, end.velocity.vy_m_s), 0.01); // and stopped

    // Eq. 8 in steady cruise. Per wheel, averaged over the cruise, the torque meets eq. 8
    // within 1 % of stall (the motor model's quasi-static accuracy, tests/unit/sim) and is
    // below it, never above by more than 0.1 % of stall: the winding inductance
    // (tau_e = L/R = 0.47 ms against a 60 degree sector of >= 2.3 ms at <= 56 rad/s)
    // delays the current after each commutation, a deficit of about I tau_e / T_sector,
    // under 0.5 % of stall at these currents (measured 0.04 to 0.24 %).
    for (unsigned w = 0; w < HAL_WHEEL_COUNT; ++w) {
        EXPECT_LT(std::abs(mean_res[w]), 0.01) << "wheel " << w;
        EXPECT_GT(deficit[w], -0.001) << "wheel " << w;
        EXPECT_LT(deficit[w], 0.01) << "wheel " << w;
    }
    // Per physics step (h = 1.667 ms, one per tick): the firmware moves the duty by up to ~70 clocks (4.7 %
    // of Vbat, so 4.7 % of stall in eq. 8) from one tick to the next, and the current follows a duty change
    // with tau_e: a step's mean current lags the new eq. 8 value by up to (tau_e/h)(1 - exp(-h/tau_e)) = 27 %
    // of that change (~1.3 % of stall), plus the commutation dip when the step holds a hall edge. 5 % of
    // stall (measured <= 3.7 %).
    EXPECT_LT(worst_res, 0.05);
}

std::vector<Param> all_params()
{
    std::vector<Param> v;
    for (int carpet = 0; carpet < 3; ++carpet) {
        for (const Table2Case &c : kCases) {
            v.push_back({c, carpet});
        }
    }
    return v;
}

INSTANTIATE_TEST_SUITE_P(Table2OnEachCarpet, HilTable2, testing::ValuesIn(all_params()), param_name);

} // namespace
} // namespace skuba::sim
