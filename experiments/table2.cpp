#include "experiments/table2.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

extern "C" {
#include "robot/kinematics.h"
}
#include "common/channels.hpp"
#include "common/constants.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "lcm_types/bus/bus.hpp"
#include "sim/fil/simulation.hpp"
#include "skuba/radio_frame_t.hpp"

namespace skuba::experiments {

const char *controller_name(WheelController c)
{
    switch (c) {
    case WheelController::VelocityPi:
        return "velocity";
    case WheelController::TorquePiEq11:
        return "torque_eq11";
    case WheelController::TorquePiExact:
        return "torque_exact";
    }
    return "?";
}

bool parse_controller(const std::string &name, WheelController *out)
{
    for (WheelController c : kControllers) {
        if (name == controller_name(c)) {
            *out = c;
            return true;
        }
    }
    return false;
}

void configure_controller(robot_config_t &cfg, WheelController c)
{
    switch (c) {
    case WheelController::VelocityPi:
        cfg.wheel.loop = MOTOR_LOOP_VELOCITY_PI;
        break;
    case WheelController::TorquePiEq11:
        cfg.wheel.loop = MOTOR_LOOP_TORQUE_PI;
        cfg.wheel.torque_form = TORQUE_TO_DUTY_EQ11;
        break;
    case WheelController::TorquePiExact:
        cfg.wheel.loop = MOTOR_LOOP_TORQUE_PI;
        cfg.wheel.torque_form = TORQUE_TO_DUTY_EXACT;
        break;
    }
}

double Trapezoid::position(double t) const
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

double Trapezoid::velocity(double t) const
{
    if (t <= 0.0 || t >= total()) {
        return 0.0;
    }
    return std::min({v, a * t, a * (total() - t)});
}

namespace {

struct PhaseAccumulator {
    double sum_sq = 0.0;
    long n = 0;
    void add(double e)
    {
        sum_sq += e * e;
        ++n;
    }
    double rms() const { return n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0; }
};

} // namespace

Table2Result run_table2(const Table2Case &c, int carpet, WheelController controller, const Table2Options &o)
{
    sim::SimulationConfig cfg;
    cfg.robots_blue = 1;
    cfg.robots_yellow = 0;
    cfg.record_inputs = false;
    cfg.camera.position_sigma_m = 0.0;
    cfg.camera.angle_sigma_rad = 0.0;
    cfg.world.current_noise_sigma_counts = 0.0;
    cfg.world.battery_noise_sigma_counts = 0.0;
    cfg.world.carpet = carpet;
    cfg.world.seed = o.seed;
    cfg.configure_robot = [controller](robot_config_t &rc) { configure_controller(rc, controller); };

    Bus bus("memq://");
    sim::Simulation sim(cfg, bus);
    sim::FirmwareRobot *robot = sim.robot(Team::Blue, 0);
    if (robot == nullptr) {
        throw std::logic_error("run_table2: no robot");
    }
    const std::size_t index = robot->index();

    // Start so that the run ends as far from the walls as it started.
    const double th = c.theta0_deg * kPi / 180.0;
    const Eigen::Vector2d dir(std::cos(th), std::sin(th));
    const Eigen::Vector2d start = -0.5 * o.distance_m * dir;
    sim.world().place_robot(index, sim::Pose2d{start.x(), start.y(), th});

    const Trapezoid traj{c.cruise_m_s, c.accel_m_s2, o.distance_m};
    const double frame = 1.0 / 60.0;
    ai::RadioLink link(static_cast<int>(Team::Blue));
    // The command of the frame starting at t is the mean velocity over that frame, so the
    // commanded displacement is the profile's distance exactly.
    sim.add_task("table2 commands", sim::clocks_per_period(60), [&](int64_t) {
        ai::RadioCommand cmd;
        cmd.robot_id = 0;
        cmd.charge = false;
        const double tp = sim.now_s() - o.start_s;
        cmd.vx_m_s = (traj.position(tp + frame) - traj.position(tp)) / frame;
        bus.set_time(sim.now_us());
        bus.publish(channel::radio_command(Team::Blue), link.encode(cmd, sim.now_us()));
    });

    Table2Result res;
    res.c = c;
    res.carpet = carpet;
    res.controller = controller;
    PhaseAccumulator acc, cruise, brake;
    double path_sq = 0.0;
    long path_n = 0;
    double margin = 1e9;
    long ticks = 0;
    const FieldGeometry &field = sim.world().config().field;
    sim.add_task("table2 record", sim::clocks_per_period(HAL_TICK_HZ), [&](int64_t) {
        const double t = sim.now_s() - o.start_s;
        const sim::RobotState s = sim.world().robot_state(index);
        const Eigen::Vector2d p = Eigen::Vector2d(s.pose.x_m, s.pose.y_m) - start;
        const double along = p.dot(dir);
        const double across = dir.x() * p.y() - dir.y() * p.x();
        margin = std::min(margin, std::min(field.length_m / 2.0 - std::abs(s.pose.x_m),
                                           field.width_m / 2.0 - std::abs(s.pose.y_m)));
        const sim::RobotPlant &plant = sim.world().robot(index);
        for (int w = 0; w < 4; ++w) {
            res.max_slip_m_s = std::max(res.max_slip_m_s, std::abs(plant.wheel_slip_m_s(w)));
        }
        if (t < 0.0) {
            return;
        }
        // The firmware's wheel set-points: its own kinematics of the command it holds.
        const robot_t &fw = robot->firmware();
        std::array<double, 4> set{}, speed{};
        if (fw.radio.have_command && fw.state == ROBOT_RUNNING) {
            const kin_body_q16_t body = {kin_q16_from_milli(fw.radio.last.vx_mm_s),
                                         kin_q16_from_milli(fw.radio.last.vy_mm_s),
                                         kin_q16_from_milli(fw.radio.last.omega_mrad_s)};
            kin_wheels_q16_t wheels;
            (void)kin_body_to_wheels_limited(&body, fw.cfg.wheel_limit_rad_s_q16, &wheels);
            for (int w = 0; w < 4; ++w) {
                set[static_cast<std::size_t>(w)] = wheels.rad_s_q16[w] / 65536.0;
            }
        }
        for (int w = 0; w < 4; ++w) {
            speed[static_cast<std::size_t>(w)] = plant.wheel_speed_rad_s(w);
        }
        // Phases by the profile the firmware is following (commands arrive within a frame).
        const double tf = t - frame;
        PhaseAccumulator *phase = nullptr;
        if (tf > 0.0 && tf < traj.ta()) {
            phase = &acc;
        } else if (tf >= traj.ta() && tf < traj.ta() + traj.tc()) {
            phase = &cruise;
        } else if (tf >= traj.ta() + traj.tc() && tf < traj.total()) {
            phase = &brake;
        }
        if (phase != nullptr) {
            for (int w = 0; w < 4; ++w) {
                phase->add(set[static_cast<std::size_t>(w)] - speed[static_cast<std::size_t>(w)]);
            }
        }
        path_sq += across * across;
        ++path_n;
        res.path_max_m = std::max(res.path_max_m, std::abs(across));
        if (o.keep_trace && ticks % std::max(1, o.trace_every_ticks) == 0) {
            res.trace.push_back({t, s.pose.x_m, s.pose.y_m, s.pose.theta_rad, along, across, set, speed});
        }
        ++ticks;
    });

    sim.advance(o.start_s + traj.total() + o.settle_s);
    bus.handle_ready();

    const sim::RobotState end = sim.world().robot_state(index);
    const Eigen::Vector2d moved = Eigen::Vector2d(end.pose.x_m, end.pose.y_m) - start;
    res.along_m = moved.dot(dir);
    res.final_position_error_m = (moved - o.distance_m * dir).norm();
    res.final_heading_error_rad = std::remainder(end.pose.theta_rad - th, 2.0 * kPi);
    res.path_rms_m = path_n > 0 ? std::sqrt(path_sq / static_cast<double>(path_n)) : 0.0;
    res.end_speed_m_s = std::hypot(end.velocity.vx_m_s, end.velocity.vy_m_s);
    res.wheel_error_rad_s = {acc.rms(), cruise.rms(), brake.rms()};
    res.field_margin_m = margin;
    return res;
}

double cruise_creep_ratio(int carpet)
{
    const sim::Carpet &cp = sim::kCarpets[static_cast<std::size_t>(std::clamp(carpet, 0, 2))];
    return (cp.wheel_rolling_resistance + cp.roller_drag) / cp.slip_stiffness;
}

std::string table2_csv_header()
{
    return "case,theta0_deg,cruise_m_s,accel_m_s2,carpet,controller,along_m,final_position_error_m,"
           "final_heading_error_rad,path_rms_m,path_max_m,wheel_err_accel_rad_s,wheel_err_cruise_rad_s,"
           "wheel_err_brake_rad_s,end_speed_m_s,max_slip_m_s";
}

std::string table2_csv_row(const Table2Result &r)
{
    char buf[512];
    std::snprintf(buf, sizeof buf, "%d,%.0f,%.2f,%.2f,%d,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.4f,%.4f",
                  r.c.number, r.c.theta0_deg, r.c.cruise_m_s, r.c.accel_m_s2, r.carpet,
                  controller_name(r.controller), r.along_m, r.final_position_error_m, r.final_heading_error_rad,
                  r.path_rms_m, r.path_max_m, r.wheel_error_rad_s.accelerating, r.wheel_error_rad_s.cruising,
                  r.wheel_error_rad_s.braking, r.end_speed_m_s, r.max_slip_m_s);
    return buf;
}

} // namespace skuba::experiments
