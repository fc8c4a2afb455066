#include "host_ai/strategy/skills.hpp"

#include <algorithm>
#include <cmath>

#include "common/constants.hpp"

namespace skuba::ai {

using Eigen::Vector2d;

namespace {

Vector2d unit_or(const Vector2d &v, const Vector2d &fallback)
{
    const double n = v.norm();
    return n > 1e-9 ? Vector2d(v / n) : fallback;
}

Vector2d rotate(const Vector2d &v, double a)
{
    const double c = std::cos(a), s = std::sin(a);
    return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

} // namespace

double ball_stop_time_s(const Vector2d &vel_m_s, double decel_m_s2)
{
    return decel_m_s2 > 0.0 ? vel_m_s.norm() / decel_m_s2 : 1e9;
}

Vector2d ball_position_at(const Vector2d &ball_m, const Vector2d &vel_m_s, double decel_m_s2, double t_s)
{
    const double v = vel_m_s.norm();
    if (v < 1e-9 || t_s <= 0.0) {
        return ball_m;
    }
    const double t = std::min(t_s, ball_stop_time_s(vel_m_s, decel_m_s2));
    const double s = v * t - 0.5 * std::max(decel_m_s2, 0.0) * t * t;
    return ball_m + vel_m_s / v * s;
}

double time_to_reach_s(double distance_m, double v0_m_s, double v_max_m_s, double a_max_m_s2)
{
    double d = std::max(0.0, distance_m);
    double v0 = std::min(v0_m_s, v_max_m_s);
    double t = 0.0;
    if (v0 < 0.0) {
        // Moving away: brake to rest first, then cover the extra distance too.
        t = -v0 / a_max_m_s2;
        d += v0 * v0 / (2.0 * a_max_m_s2);
        v0 = 0.0;
    }
    const double s_acc = (v_max_m_s * v_max_m_s - v0 * v0) / (2.0 * a_max_m_s2);
    if (d <= s_acc) {
        return t + (-v0 + std::sqrt(v0 * v0 + 2.0 * a_max_m_s2 * d)) / a_max_m_s2;
    }
    return t + (v_max_m_s - v0) / a_max_m_s2 + (d - s_acc) / v_max_m_s;
}

Intercept earliest_intercept(const Vector2d &ball_m, const Vector2d &ball_vel_m_s, double decel_m_s2,
                             const Vector2d &robot_m, const Vector2d &robot_vel_m_s, double v_max_m_s,
                             double a_max_m_s2, double reach_m, double step_s)
{
    const double v = ball_vel_m_s.norm();
    Intercept out;
    if (v > 1e-9) {
        const Vector2d along = ball_vel_m_s / v;
        const double stop_s = ball_stop_time_s(ball_vel_m_s, decel_m_s2);
        const double horizon = std::min(stop_s, 10.0);
        const double half_decel = 0.5 * std::max(decel_m_s2, 0.0);
        for (double t = 0.0; t <= horizon; t += step_s) {
            // ball_position_at(ball_m, ball_vel_m_s, decel_m_s2, t), its invariants taken
            // out of the loop (the same operations).
            Vector2d b = ball_m;
            if (t > 0.0) {
                const double tc = std::min(t, stop_s);
                b = ball_m + along * (v * tc - half_decel * tc * tc);
            }
            const Vector2d r = b + along * reach_m; // in front of the ball, facing it
            const Vector2d to = r - robot_m;
            const double dist = to.norm();
            const double v0 = dist > 1e-9 ? robot_vel_m_s.dot(to / dist) : 0.0;
            if (time_to_reach_s(dist, v0, v_max_m_s, a_max_m_s2) <= t) {
                out.ball_m = b;
                out.robot_m = r;
                out.t_s = t;
                return out;
            }
        }
    }
    // Nothing reachable on the way: the rest point, approached from the robot's side.
    out.ball_m = ball_position_at(ball_m, ball_vel_m_s, decel_m_s2,
                                  std::min(ball_stop_time_s(ball_vel_m_s, decel_m_s2), 10.0));
    out.robot_m = out.ball_m + unit_or(robot_m - out.ball_m, Vector2d(-1.0, 0.0)) * reach_m;
    const Vector2d to = out.robot_m - robot_m;
    const double dist = to.norm();
    out.t_s = std::max(
        time_to_reach_s(dist, dist > 1e-9 ? robot_vel_m_s.dot(to / dist) : 0.0, v_max_m_s, a_max_m_s2),
        v > 1e-9 ? ball_stop_time_s(ball_vel_m_s, decel_m_s2) : 0.0);
    out.ball_stopped = true;
    return out;
}

std::optional<Crossing> crossing_x(const Vector2d &ball_m, const Vector2d &vel_m_s, double decel_m_s2,
                                   double line_x)
{
    const double v = vel_m_s.norm();
    if (v < 1e-9) {
        return std::nullopt;
    }
    const Vector2d d = vel_m_s / v;
    if (std::abs(d.x()) < 1e-9) {
        return std::nullopt;
    }
    const double s = (line_x - ball_m.x()) / d.x();
    if (s < 0.0) {
        return std::nullopt;
    }
    double t = s / v;
    if (decel_m_s2 > 0.0) {
        const double disc = v * v - 2.0 * decel_m_s2 * s;
        if (disc < 0.0) {
            return std::nullopt; // stops before the line
        }
        t = (v - std::sqrt(disc)) / decel_m_s2;
    }
    return Crossing{ball_m.y() + d.y() * s, t};
}

double chip_carry_m(double speed_m_s, double launch_angle_rad)
{
    return speed_m_s * speed_m_s * std::sin(2.0 * launch_angle_rad) / kGravity_m_s2;
}

std::optional<double> chip_speed_m_s(double clear_from_m, double clear_to_m, double obstacle_height_m,
                                     double land_before_m, double launch_angle_rad, double max_speed_m_s)
{
    const double tan_a = std::tan(launch_angle_rad);
    const double cos_a = std::cos(launch_angle_rad);
    double v2 = 0.0;
    for (double x : {clear_from_m, clear_to_m}) {
        const double rise = x * tan_a - obstacle_height_m;
        if (rise <= 0.0) {
            return std::nullopt; // too close: the ball cannot be over it yet
        }
        // z(x) = x tan a - g x^2 / (2 v^2 cos^2 a) >= h
        v2 = std::max(v2, kGravity_m_s2 * x * x / (2.0 * cos_a * cos_a * rise));
    }
    const double v = std::sqrt(v2) * 1.05; // a margin over the obstacle
    if (v > max_speed_m_s || chip_carry_m(v, launch_angle_rad) > land_before_m) {
        return std::nullopt;
    }
    return v;
}

double pass_speed_m_s(double distance_m, double arrival_speed_m_s, double decel_m_s2, double max_speed_m_s)
{
    return std::min(max_speed_m_s, std::sqrt(arrival_speed_m_s * arrival_speed_m_s +
                                             2.0 * std::max(decel_m_s2, 0.0) * std::max(distance_m, 0.0)));
}

std::optional<Vector2d> reachable_kick_direction(const FieldGeometry &field, const MotionMargins &margins,
                                                 const Vector2d &ball_m, const Vector2d &dir, double offset_m,
                                                 double max_turn_rad)
{
    const double hx = field.half_length_m() + margins.runoff_m(field) - 0.01;
    const double hy = field.half_width_m() + margins.runoff_m(field) - 0.01;
    auto ok = [&](const Vector2d &u) {
        const Vector2d p = ball_m - u * offset_m;
        return std::abs(p.x()) <= hx && std::abs(p.y()) <= hy;
    };
    const Vector2d u0 = unit_or(dir, Vector2d(1.0, 0.0));
    const Vector2d in = inward_direction(field, ball_m);
    constexpr double kStep = 0.05;
    for (double a = 0.0; a <= max_turn_rad + 1e-9; a += kStep) {
        const Vector2d l = rotate(u0, a), r = rotate(u0, -a);
        // Of the two turns, the one pointing more into the field first.
        const bool left_first = l.dot(in) >= r.dot(in);
        for (const Vector2d &u : {left_first ? l : r, left_first ? r : l}) {
            if (ok(u)) {
                return u;
            }
        }
    }
    return std::nullopt;
}

Vector2d inward_direction(const FieldGeometry &field, const Vector2d &ball_m)
{
    constexpr double kNearWall = 0.3;
    Vector2d n = Vector2d::Zero();
    if (std::abs(ball_m.x()) > field.half_length_m() - kNearWall) {
        n.x() = ball_m.x() > 0.0 ? -1.0 : 1.0;
    }
    if (std::abs(ball_m.y()) > field.half_width_m() - kNearWall) {
        n.y() = ball_m.y() > 0.0 ? -1.0 : 1.0;
    }
    return unit_or(n, unit_or(-ball_m, Vector2d(1.0, 0.0)));
}

Vector2d defense_area_exit(const FieldGeometry &field, const Vector2d &from_m, const Vector2d &towards_m,
                           double margin_m)
{
    if (field.in_defense_area(towards_m, Side::Left, margin_m)) {
        return push_out_of_defense_area(field, towards_m, Side::Left, margin_m);
    }
    double lo = 0.0, hi = 1.0; // lo inside (or the start), hi outside
    for (int i = 0; i < 40; ++i) {
        const double m = 0.5 * (lo + hi);
        if (field.in_defense_area(from_m + m * (towards_m - from_m), Side::Left, margin_m)) {
            lo = m;
        } else {
            hi = m;
        }
    }
    return from_m + hi * (towards_m - from_m);
}

Vector2d push_out_of_defense_area(const FieldGeometry &field, const Vector2d &p, Side side, double margin_m)
{
    if (!field.in_defense_area(p, side, margin_m)) {
        return p;
    }
    constexpr double kOut = 1e-3;
    const double s = side == Side::Left ? 1.0 : -1.0;
    const Vector2d q(s * p.x(), p.y()); // mirrored: our goal at -x
    const double gx = -field.half_length_m();
    Vector2d best = q;
    if (field.defense_shape == DefenseAreaShape::Rectangle) {
        const Vector2d front(gx + field.defense_depth_m + margin_m + kOut, q.y());
        const double side_y = 0.5 * field.defense_width_m + margin_m + kOut;
        const Vector2d flank(q.x(), q.y() >= 0.0 ? side_y : -side_y);
        best = (front - q).norm() <= (flank - q).norm() ? front : flank;
    } else {
        const double hs = 0.5 * field.defense_stretch_m;
        const Vector2d on(gx, std::clamp(q.y(), -hs, hs));
        const Vector2d d = unit_or(q - on, Vector2d(1.0, 0.0));
        best = on + d * (field.defense_radius_m + margin_m + kOut);
    }
    return {s * best.x(), best.y()};
}

Eigen::Vector2d limit_closing_speed(const Eigen::Vector2d &pos_m, const Eigen::Vector2d &vel_m_s,
                                    const std::vector<Eigen::Vector2d> &others_m,
                                    const std::vector<Eigen::Vector2d> &others_vel_m_s,
                                    double crash_speed_m_s, double contact_distance_m,
                                    const ClosingSpeedLimit &limit)
{
    const double contact = std::max(0.0, crash_speed_m_s - limit.margin_m_s);
    Eigen::Vector2d v = vel_m_s;
    for (std::size_t k = 0; k < others_m.size(); ++k) {
        const Eigen::Vector2d d = others_m[k] - pos_m;
        const double dist = d.norm();
        if (dist > limit.range_m || dist < 1e-9) {
            continue;
        }
        const Eigen::Vector2d n = d / dist;
        const Eigen::Vector2d vo = k < others_vel_m_s.size() ? others_vel_m_s[k] : Eigen::Vector2d::Zero();
        const double own = v.dot(n);
        if (own <= 0.0) {
            continue; // moving away or sideways
        }
        const double closing = own - vo.dot(n);
        const double gap =
            std::max(0.0, dist - contact_distance_m - std::max(0.0, closing) * limit.latency_s);
        const double allowed = std::sqrt(contact * contact + 2.0 * limit.decel_m_s2 * gap);
        if (closing > allowed) {
            const double new_own = std::max(0.0, own - (closing - allowed));
            v += (new_own - own) * n;
        }
    }
    return v;
}

} // namespace skuba::ai
