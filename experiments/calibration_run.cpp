#include "experiments/calibration_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "common/channels.hpp"
#include "common/constants.hpp"
#include "sim/fil/simulation.hpp"

namespace skuba::experiments {

std::vector<ExcitationSegment> default_excitation()
{
    std::vector<ExcitationSegment> v;
    const double hold = 1.4, rest = 0.25;
    auto pair = [&](Eigen::Vector3d c) {
        v.push_back({c, hold});
        v.push_back({Eigen::Vector3d::Zero(), rest});
        v.push_back({-c, hold});
        v.push_back({Eigen::Vector3d::Zero(), rest});
    };
    for (double s : {0.5, 1.0}) {
        pair({s, 0.0, 0.0});
        pair({0.0, s, 0.0});
        pair({s * 0.7, s * 0.7, 0.0});
        pair({s * 0.7, -s * 0.7, 0.0});
        pair({0.0, 0.0, 3.0 * s});
        // Translation with rotation in both senses, so that no translation is correlated
        // with omega over the sequence (else E's coupling terms absorb nonlinearities).
        pair({s * 0.6, 0.0, 2.0 * s});
        pair({s * 0.6, 0.0, -2.0 * s});
        pair({0.0, s * 0.6, 2.0 * s});
        pair({0.0, s * 0.6, -2.0 * s});
    }
    return v;
}

Calibrator::Calibrator(Bus &bus, Team team, int robot_id, std::vector<ExcitationSegment> sequence,
                       CalibratorOptions options)
    : bus_(bus), team_(team), id_(robot_id), seq_(std::move(sequence)), opt_(options), link_(static_cast<int>(team))
{
    bus_.subscribe<vision_detection_t>(channel::kVision, [this](const vision_detection_t &m) { on_vision(m); });
}

double Calibrator::duration_s() const
{
    double t = 0.0;
    for (const ExcitationSegment &s : seq_) {
        t += s.duration_s;
    }
    return t + 0.5; // and a stop at the end
}

bool Calibrator::done(double t_s) const { return start_s_ >= 0.0 && t_s - start_s_ >= duration_s(); }

Eigen::Vector3d sequence_command(const std::vector<ExcitationSegment> &seq, double t, double accel_m_s2,
                                 double accel_rad_s2)
{
    // Piecewise constant targets, reached by ramps at the given accelerations.
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    double t0 = 0.0;
    if (t < 0.0) {
        return prev;
    }
    for (const ExcitationSegment &s : seq) {
        if (t < t0 + s.duration_s) {
            const double dt = t - t0;
            Eigen::Vector3d c = s.command;
            const Eigen::Vector2d dv = (s.command - prev).head<2>();
            const double tv = dv.norm() / accel_m_s2;
            const double tw = std::abs(s.command.z() - prev.z()) / accel_rad_s2;
            if (dt < tv) {
                c.head<2>() = prev.head<2>() + dv * (dt / tv);
            }
            if (dt < tw) {
                c.z() = prev.z() + (s.command.z() - prev.z()) * (dt / tw);
            }
            return c;
        }
        t0 += s.duration_s;
        prev = s.command;
    }
    // After the end: ramp down to rest.
    const double dt = t - t0;
    Eigen::Vector3d c = prev;
    const double tv = prev.head<2>().norm() / accel_m_s2, tw = std::abs(prev.z()) / accel_rad_s2;
    c.head<2>() *= tv > 0.0 ? std::max(0.0, 1.0 - dt / tv) : 0.0;
    c.z() *= tw > 0.0 ? std::max(0.0, 1.0 - dt / tw) : 0.0;
    return c;
}

Eigen::Vector3d Calibrator::command_at(double t) const
{
    return sequence_command(seq_, t, opt_.accel_m_s2, opt_.accel_rad_s2);
}

bool Calibrator::steady_at(double t) const
{
    // True when the command has been at its segment's value for settle_s.
    double t0 = 0.0;
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    for (const ExcitationSegment &s : seq_) {
        if (t < t0 + s.duration_s) {
            const double ramp = std::max((s.command - prev).head<2>().norm() / opt_.accel_m_s2,
                                         std::abs(s.command.z() - prev.z()) / opt_.accel_rad_s2);
            return t - t0 >= ramp + opt_.settle_s;
        }
        t0 += s.duration_s;
        prev = s.command;
    }
    return false;
}

void Calibrator::tick(double t_s, std::int64_t utime)
{
    if (start_s_ < 0.0) {
        start_s_ = t_s;
    }
    const double t = t_s - start_s_;
    ai::RadioCommand c;
    c.robot_id = id_;
    c.charge = false;
    if (t < duration_s()) {
        const Eigen::Vector3d v = command_at(t);
        c.vx_m_s = v.x();
        c.vy_m_s = v.y();
        c.omega_rad_s = v.z();
    }
    bus_.publish(channel::radio_command(team_), link_.encode(c, utime));
}

void Calibrator::on_vision(const vision_detection_t &m)
{
    const std::vector<vision_robot_t> &robots = team_ == Team::Blue ? m.robots_blue : m.robots_yellow;
    bool found = false;
    for (const vision_robot_t &r : robots) {
        if (r.robot_id != id_) {
            continue;
        }
        if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.orientation) ||
            !std::isfinite(m.t_capture)) {
            continue;
        }
        seen_.push_back({m.t_capture, r.x / 1000.0, r.y / 1000.0, r.orientation});
        found = true;
        break;
    }
    if (!found) {
        ++rejected_;
    }
}

CalibrationOutcome Calibrator::finish() const
{
    CalibrationOutcome out;
    out.vision_rejected = rejected_;
    // One pose per capture time (two cameras see the robot in their overlap): the mean.
    std::map<double, std::vector<Seen>> by_time;
    for (const Seen &s : seen_) {
        by_time[s.t].push_back(s);
    }
    std::vector<Seen> track;
    for (const auto &[t, v] : by_time) {
        Seen m{t, 0.0, 0.0, 0.0};
        double sc = 0.0, ss = 0.0;
        for (const Seen &s : v) {
            m.x += s.x / static_cast<double>(v.size());
            m.y += s.y / static_cast<double>(v.size());
            sc += std::cos(s.theta);
            ss += std::sin(s.theta);
        }
        m.theta = std::atan2(ss, sc);
        track.push_back(m);
    }
    out.vision_frames = track.size();
    // Unwrap the heading, then robot-frame velocities by central differences.
    for (std::size_t i = 1; i < track.size(); ++i) {
        track[i].theta = track[i - 1].theta + wrap_angle(track[i].theta - track[i - 1].theta);
    }
    struct Vel {
        double t;
        Eigen::Vector3d v;
    };
    std::vector<Vel> vel;
    const std::size_t k = static_cast<std::size_t>(std::max(1, opt_.diff_half_window));
    for (std::size_t i = k; i + k < track.size(); ++i) {
        const Seen &a = track[i - k], &b = track[i + k];
        const double dt = b.t - a.t;
        if (!(dt > 0.0)) {
            continue;
        }
        const double vx = (b.x - a.x) / dt, vy = (b.y - a.y) / dt, w = (b.theta - a.theta) / dt;
        const double th = track[i].theta; // rotate the field velocity into the robot frame
        const double c = std::cos(th), s = std::sin(th);
        vel.push_back({track[i].t - start_s_, Eigen::Vector3d(c * vx + s * vy, -s * vx + c * vy, w)});
    }
    // Latency: the shift of the command signal that best explains the seen velocities.
    double best = std::numeric_limits<double>::infinity();
    for (double lag = 0.0; lag <= opt_.max_latency_s + 1e-12; lag += 1.0 / 600.0) {
        double sum = 0.0;
        for (const Vel &v : vel) {
            sum += (command_at(v.t - lag) - v.v).squaredNorm();
        }
        if (sum < best) {
            best = sum;
            out.latency_s = lag;
        }
    }
    std::vector<ai::BodyGainSample> samples;
    for (const Vel &v : vel) {
        const double tc = v.t - out.latency_s;
        if (tc > 0.0 && steady_at(tc) && steady_at(tc - 2.0 * static_cast<double>(k) / 60.0)) {
            samples.push_back({command_at(tc), v.v});
        }
    }
    out.fit = ai::fit_body_gain(samples, opt_.fit);
    return out;
}

std::vector<ExcitationSegment> test_path()
{
    return {{{1.0, 0.0, 0.0}, 1.2}, {{0.0, 0.8, 0.0}, 1.2}, {{0.8, 0.0, 1.2}, 1.6}, {{-0.6, -0.6, 0.0}, 1.5}};
}

PathRun run_test_path(int carpet, const std::optional<ai::BodyCorrection> &correction, std::uint64_t seed)
{
    sim::SimulationConfig cfg;
    cfg.robots_blue = 1;
    cfg.robots_yellow = 0;
    cfg.record_inputs = false;
    cfg.world.carpet = carpet;
    cfg.world.seed = seed;
    Bus bus("memq://");
    sim::Simulation sim(cfg, bus);
    const std::size_t index = sim.robot(Team::Blue, 0)->index();
    const sim::Pose2d start{-1.5, -1.0, 0.0};
    sim.world().place_robot(index, start);
    const std::vector<ExcitationSegment> legs = test_path();
    double total = 0.0;
    for (const ExcitationSegment &l : legs) {
        total += l.duration_s;
    }
    const double t0 = 0.2, acc = 2.0, acc_rot = 6.0;
    ai::RadioLink link(static_cast<int>(Team::Blue));
    link.set_body_correction(correction);
    sim.add_task("test path", sim::clocks_per_period(60), [&](std::int64_t) {
        const Eigen::Vector3d v = sequence_command(legs, sim.now_s() - t0, acc, acc_rot);
        ai::RadioCommand c;
        c.charge = false;
        c.vx_m_s = v.x();
        c.vy_m_s = v.y();
        c.omega_rad_s = v.z();
        bus.set_time(sim.now_us());
        bus.publish(channel::radio_command(Team::Blue), link.encode(c, sim.now_us()));
    });
    PathRun run;
    run.carpet = carpet;
    run.corrected = correction.has_value();
    // The ideal path: the command of each 60 Hz frame held over the frame, integrated
    // exactly per 600 Hz tick (heading first, then the field velocity at mid-tick).
    Eigen::Vector3d ideal(start.x_m, start.y_m, start.theta_rad);
    double sum_sq = 0.0;
    long n = 0, ticks = 0;
    const double tick = 1.0 / 600.0;
    sim.add_task("test path record", sim::clocks_per_period(600), [&](std::int64_t) {
        const double t = sim.now_s();
        const double tf = std::floor((t - tick - t0) * 60.0 + 1e-9) / 60.0; // frame in force during the last tick
        const Eigen::Vector3d v = sequence_command(legs, tf, acc, acc_rot);
        const double th_mid = ideal.z() + 0.5 * v.z() * tick;
        ideal.x() += (std::cos(th_mid) * v.x() - std::sin(th_mid) * v.y()) * tick;
        ideal.y() += (std::sin(th_mid) * v.x() + std::cos(th_mid) * v.y()) * tick;
        ideal.z() += v.z() * tick;
        const sim::RobotState s = sim.world().robot_state(index);
        const double e = std::hypot(s.pose.x_m - ideal.x(), s.pose.y_m - ideal.y());
        if (t >= t0) {
            sum_sq += e * e;
            ++n;
            if (ticks++ % 6 == 0) {
                run.trace.push_back({t - t0, s.pose.x_m, s.pose.y_m, s.pose.theta_rad, ideal.x(), ideal.y(), ideal.z()});
            }
        }
        run.final_error_m = e;
        run.final_heading_error_rad = wrap_angle(s.pose.theta_rad - ideal.z());
    });
    sim.advance(t0 + total + 1.0);
    run.rms_error_m = n > 0 ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
    return run;
}

CalibrationOutcome calibrate_in_simulator(int carpet, std::uint64_t seed, const std::vector<ExcitationSegment> &sequence,
                                          const CalibratorOptions &options)
{
    sim::SimulationConfig cfg;
    cfg.robots_blue = 1;
    cfg.robots_yellow = 0;
    cfg.record_inputs = false;
    cfg.world.carpet = carpet;
    cfg.world.seed = seed;
    Bus bus("memq://");
    sim::Simulation sim(cfg, bus);
    sim.world().place_robot(sim.robot(Team::Blue, 0)->index(), sim::Pose2d{0.0, 0.0, 0.0});
    Calibrator cal(bus, Team::Blue, 0, sequence, options);
    sim.add_task("calibrator", sim::clocks_per_period(60), [&](std::int64_t) {
        bus.set_time(sim.now_us());
        cal.tick(sim.now_s(), sim.now_us());
    });
    sim.advance(cal.duration_s() + 0.1);
    bus.handle_ready();
    return cal.finish();
}

} // namespace skuba::experiments
