// Synthetic SSL-Vision for the VisionModule tests: ground truth in SI, detection frames
// in mm with seeded Gaussian noise. No wall clock anywhere.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "host_ai/vision/vision_module.hpp"
#include "skuba/vision_detection_t.hpp"

namespace skuba::ai::test {

constexpr double kFrameDtS = 1.0 / 60.0;
constexpr double kPosNoiseM = 0.002;
constexpr double kAngleNoiseRad = 0.01;

struct TrueRobot {
    Team team = Team::Blue;
    int id = 0;
    Eigen::Vector3d pose = Eigen::Vector3d::Zero(); // x_m, y_m, theta_rad
};

// Builds detection frames; noise from one seeded generator.
class FrameMaker {
public:
    explicit FrameMaker(unsigned seed, double pos_noise_m = kPosNoiseM,
                        double angle_noise_rad = kAngleNoiseRad)
        : rng_(seed), pos_(0.0, pos_noise_m), ang_(0.0, angle_noise_rad)
    {
    }

    // Measured (noisy) robot pose in m/rad, as the frame will carry it.
    Eigen::Vector3d noisy(const Eigen::Vector3d &pose)
    {
        return Eigen::Vector3d(pose.x() + pos_(rng_), pose.y() + pos_(rng_),
                               std::remainder(pose.z() + ang_(rng_), 2.0 * M_PI));
    }
    Eigen::Vector2d noisy(const Eigen::Vector2d &p)
    {
        return Eigen::Vector2d(p.x() + pos_(rng_), p.y() + pos_(rng_));
    }

    static skuba::vision_detection_t frame(double t_capture_s, int camera_id, int frame_number)
    {
        skuba::vision_detection_t f{};
        f.utime = static_cast<int64_t>(t_capture_s * 1e6);
        f.frame_number = frame_number;
        f.t_capture = t_capture_s;
        f.t_sent = t_capture_s + 0.005;
        f.camera_id = camera_id;
        f.n_balls = 0;
        f.n_robots_yellow = 0;
        f.n_robots_blue = 0;
        return f;
    }

    // Adds a robot detection at an already measured pose (m, rad).
    static void add_robot(skuba::vision_detection_t &f, Team team, int id, const Eigen::Vector3d &meas)
    {
        skuba::vision_robot_t r{};
        r.confidence = 0.9f;
        r.robot_id = id;
        r.x = static_cast<float>(meas.x() * 1000.0);
        r.y = static_cast<float>(meas.y() * 1000.0);
        r.orientation = static_cast<float>(meas.z());
        r.height = 150.0f;
        if (team == Team::Blue) {
            f.robots_blue.push_back(r);
            f.n_robots_blue = static_cast<int16_t>(f.robots_blue.size());
        } else {
            f.robots_yellow.push_back(r);
            f.n_robots_yellow = static_cast<int16_t>(f.robots_yellow.size());
        }
    }

    static void add_ball(skuba::vision_detection_t &f, const Eigen::Vector2d &meas)
    {
        skuba::vision_ball_t b{};
        b.confidence = 0.9f;
        b.area = 80.0f;
        b.x = static_cast<float>(meas.x() * 1000.0);
        b.y = static_cast<float>(meas.y() * 1000.0);
        f.balls.push_back(b);
        f.n_balls = static_cast<int16_t>(f.balls.size());
    }

    std::mt19937 &rng() { return rng_; }

private:
    std::mt19937 rng_;
    std::normal_distribution<double> pos_;
    std::normal_distribution<double> ang_;
};

// Lissajous curve: up to about 2.6 m/s and 2.9 m/s^2, turning while it drives.
inline Eigen::Vector3d lissajous_pose(double t)
{
    return Eigen::Vector3d(1.5 * std::sin(1.4 * t), 1.0 * std::sin(1.6 * t + 0.5),
                           std::remainder(0.3 + 1.0 * t + 0.8 * std::sin(1.3 * t), 2.0 * M_PI));
}
inline Eigen::Vector3d lissajous_vel(double t)
{
    return Eigen::Vector3d(1.5 * 1.4 * std::cos(1.4 * t), 1.0 * 1.6 * std::cos(1.6 * t + 0.5),
                           1.0 + 0.8 * 1.3 * std::cos(1.3 * t));
}

// A robot that follows robot-frame velocity commands with a first-order response
// (time constant tau_s), integrated finely (the same physics the filter assumes).
struct CommandedRobot {
    Eigen::Vector3d pose = Eigen::Vector3d::Zero();
    Eigen::Vector3d vel = Eigen::Vector3d::Zero(); // field frame
    double tau_lin_s = 0.1;
    double tau_ang_s = 0.1;

    void step(const Eigen::Vector3d &cmd, double dt)
    {
        const double c = std::cos(pose.z()), s = std::sin(pose.z());
        const Eigen::Vector2d target(c * cmd.x() - s * cmd.y(), s * cmd.x() + c * cmd.y());
        const Eigen::Vector2d v = vel.head<2>();
        pose.head<2>() += v * dt;
        pose.z() = std::remainder(pose.z() + vel.z() * dt, 2.0 * M_PI);
        vel.head<2>() += (target - v) * (dt / tau_lin_s);
        vel.z() += (cmd.z() - vel.z()) * (dt / tau_ang_s);
    }
};

// Robot-frame command profile: curves at up to about 2.5 m/s, ramped in over 1 s.
inline Eigen::Vector3d command_profile(double t)
{
    const double ramp = std::min(1.0, std::max(0.0, t / 1.0));
    return ramp *
           Eigen::Vector3d(1.8 + 0.6 * std::sin(0.9 * t), 0.8 * std::sin(1.3 * t), 1.5 * std::sin(0.7 * t));
}

inline double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

} // namespace skuba::ai::test
