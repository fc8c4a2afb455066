#include "sim/drive.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace skuba::sim {
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

Eigen::Vector2d wheel_drive_direction(const ChassisParams &p, int wheel)
{
    const double a = p.wheel_angle_deg[static_cast<std::size_t>(wheel)] * kDegToRad;
    return {-std::sin(a), std::cos(a)};
}

Eigen::Vector2d wheel_position(const ChassisParams &p, int wheel)
{
    const double a = p.wheel_angle_deg[static_cast<std::size_t>(wheel)] * kDegToRad;
    return {p.wheel_distance_m * std::cos(a), p.wheel_distance_m * std::sin(a)};
}

void apply_carpet(TractionInput &in, const Carpet &carpet)
{
    in.mu = carpet.wheel_mu;
    in.rolling_resistance = carpet.wheel_rolling_resistance;
    in.roller_drag = carpet.roller_drag;
    in.slip_stiffness = carpet.slip_stiffness;
}

std::array<double, 4> wheel_normal_loads(const ChassisParams &p, const Eigen::Vector2d &accel_robot_m_s2)
{
    // Rigid chassis on four equal contact springs: the loads are affine in the contact
    // position, N_i = [1 p_i^T] lambda, with sum N_i = m g and sum N_i p_i = -h m a.
    Eigen::Matrix<double, 3, 4> a;
    for (int i = 0; i < 4; ++i) {
        const Eigen::Vector2d pos = wheel_position(p, i);
        a(0, i) = 1.0;
        a(1, i) = pos.x();
        a(2, i) = pos.y();
    }
    const Eigen::Vector3d b(p.mass_kg * kGravity_m_s2, -p.cg_height_m * p.mass_kg * accel_robot_m_s2.x(),
                            -p.cg_height_m * p.mass_kg * accel_robot_m_s2.y());
    const Eigen::Matrix3d aat = a * a.transpose();
    const Eigen::Vector4d n = a.transpose() * aat.ldlt().solve(b);
    std::array<double, 4> out{};
    for (int i = 0; i < 4; ++i) {
        out[static_cast<std::size_t>(i)] = std::max(0.0, n(i));
    }
    return out;
}

std::array<double, 4> wheel_normal_loads(const ChassisParams &p, const TractionOutput &last,
                                         double heading_rad)
{
    const double c = std::cos(heading_rad), s = std::sin(heading_rad);
    const Eigen::Vector2d f = last.force_field_n;
    const Eigen::Vector2d f_robot(c * f.x() + s * f.y(), -s * f.x() + c * f.y());
    return wheel_normal_loads(p, f_robot / p.mass_kg);
}

TractionOutput solve_traction(const ChassisParams &p, const TractionInput &in)
{
    std::array<Eigen::Vector2d, 4> dirs;
    for (int i = 0; i < 4; ++i) {
        dirs[static_cast<std::size_t>(i)] = wheel_drive_direction(p, i);
    }
    return solve_traction(p, dirs, in);
}

TractionOutput solve_traction(const ChassisParams &p, const std::array<Eigen::Vector2d, 4> &drive_dirs,
                              const TractionInput &in)
{
    TractionOutput out;
    const double h = in.dt_s;
    const double r = p.wheel_radius_m;
    const double jw = in.wheel_inertia_kg_m2;
    const double c = std::cos(in.heading_rad);
    const double s = std::sin(in.heading_rad);

    Eigen::Matrix<double, 4, 3> g;
    for (int i = 0; i < 4; ++i) {
        const Eigen::Vector2d &u = drive_dirs[static_cast<std::size_t>(i)];
        g(i, 0) = c * u.x() - s * u.y();
        g(i, 1) = s * u.x() + c * u.y();
        g(i, 2) = p.wheel_distance_m;
    }
    const Eigen::Vector3d minv(1.0 / p.mass_kg, 1.0 / p.mass_kg, 1.0 / p.inertia_kg_m2);
    const Eigen::Vector3d qdot(in.velocity_m_s.x(), in.velocity_m_s.y(), in.omega_rad_s);

    // Roller drag, explicit: wheel i's rollers roll at the chassis velocity's component
    // along the wheel's axis n_i = (cos a_i, sin a_i) (rotation adds nothing radially).
    const Eigen::Vector2d v_robot(c * qdot.x() + s * qdot.y(), -s * qdot.x() + c * qdot.y());
    Eigen::Vector3d drag_gen = Eigen::Vector3d::Zero();
    if (in.roller_drag > 0.0) {
        for (int i = 0; i < 4; ++i) {
            const std::size_t k = static_cast<std::size_t>(i);
            const Eigen::Vector2d &u = drive_dirs[k];
            const Eigen::Vector2d n(u.y(), -u.x()); // (cos a, sin a)
            const double lateral = v_robot.dot(n);
            const double fr = -in.roller_drag * std::max(0.0, in.normal_force_n[k]) *
                              std::clamp(lateral / p.roller_drag_speed_m_s, -1.0, 1.0);
            out.roller_force_n[k] = fr;
            drag_gen.x() += fr * (c * n.x() - s * n.y());
            drag_gen.y() += fr * (s * n.x() + c * n.y());
        }
    }
    const Eigen::Vector3d qdot_free = qdot + h * minv.cwiseProduct(drag_gen);

    Eigen::Matrix4d a = h * g * minv.asDiagonal() * g.transpose();
    Eigen::Vector4d b;
    Eigen::Vector4d limit;
    std::array<double, 4> free_torque{};
    for (int i = 0; i < 4; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        const double w = in.wheel_speed_rad_s[k];
        // Rolling resistance c_rr N at the rim, smoothed through zero speed (1 rad/s).
        const double rr = in.rolling_resistance * in.normal_force_n[k] * r * std::clamp(w / 1.0, -1.0, 1.0);
        free_torque[k] = in.drive_torque_nm[k] - rr;
        double compliance = p.creep_compliance_m_s_per_n;
        if (in.slip_stiffness > 0.0) {
            // Slip ratio proportional to the force: slip = |v| F / (C_kappa N).
            const double ground = std::max(std::fabs(g.row(i).dot(qdot)), p.creep_speed_floor_m_s);
            compliance = ground / (in.slip_stiffness * std::max(in.normal_force_n[k], 0.05));
        }
        a(i, i) += h * r * r / jw + compliance;
        b(i) = r * w + h * r * free_torque[k] / jw - g.row(i).dot(qdot_free);
        limit(i) = in.mu * std::max(0.0, in.normal_force_n[k]);
    }

    Eigen::Vector4d f = Eigen::Vector4d::Zero();
    for (int iter = 0; iter < 8; ++iter) {
        for (int i = 0; i < 4; ++i) {
            double rhs = b(i);
            for (int j = 0; j < 4; ++j) {
                if (j != i) {
                    rhs -= a(i, j) * f(j);
                }
            }
            f(i) = std::clamp(rhs / a(i, i), -limit(i), limit(i));
        }
    }

    const Eigen::Vector3d qdot_new = qdot_free + h * minv.cwiseProduct(g.transpose() * f);
    for (int i = 0; i < 4; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        out.force_n[k] = f(i);
        out.wheel_speed_rad_s[k] = in.wheel_speed_rad_s[k] + h * (free_torque[k] - r * f(i)) / jw;
        out.slip_m_s[k] = r * out.wheel_speed_rad_s[k] - g.row(i).dot(qdot_new);
        out.sliding[k] = std::fabs(f(i)) >= limit(i) * (1.0 - 1e-9);
    }
    const Eigen::Vector3d gen = g.transpose() * f + drag_gen;
    out.force_field_n = gen.head<2>();
    out.torque_nm = gen(2);
    return out;
}

} // namespace skuba::sim
