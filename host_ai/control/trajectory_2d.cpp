#include "host_ai/control/trajectory_2d.hpp"

#include "host_ai/control/bang_bang.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include "common/constants.hpp"

namespace skuba::ai {
namespace {

constexpr int kMaxBisection = 40;

struct AxisProblem {
    double d, v0, v1;
};

struct SyncResult {
    double alpha = kPi / 4.0;
    double sin_a = std::sqrt(0.5);
    double cos_a = std::sqrt(0.5);
    double tx = 0.0;
    double ty = 0.0;
    int iterations = 0;
    bool synchronised = false;
    bool waits = false; // synchronised because the early axis ends at rest and waits
};

// Time of one axis at a split limit (+inf when its final velocity exceeds the split cap).
inline double axis_time(const AxisProblem &p, double a, double v)
{
    if (!(a > 0.0) || !(v > 0.0)) {
        return (p.d == 0.0 && p.v0 == p.v1) ? 0.0 : std::numeric_limits<double>::infinity();
    }
    if (std::abs(p.v1) > v)
        return std::numeric_limits<double>::infinity();
    const detail::Shape sh = detail::solve_shape(p.d, p.v0, p.v1, a, v);
    return sh.brake_s + sh.ramp1_s + sh.cruise_s + sh.ramp2_s;
}

// Finds alpha in (0, pi/2) with t_x(alpha) == t_y(alpha). t_x is non-increasing and t_y
// non-decreasing in alpha when the start is within the split caps (larger limits never
// make an axis slower), so the sign change of t_x - t_y is found; when an axis time jumps there (erratum 7)
// the times never get within the tolerance. An evaluation where the early axis ends at rest is valid too
// (that axis waits at its goal) and is kept as the best such alternative.
SyncResult synchronise(const AxisProblem &px, const AxisProblem &py, const Limits2D &lim,
                       const Trajectory2DOptions &opt)
{
    const bool x_idle = px.d == 0.0 && px.v0 == 0.0 && px.v1 == 0.0;
    const bool y_idle = py.d == 0.0 && py.v0 == 0.0 && py.v1 == 0.0;
    if (x_idle || y_idle) {
        // One axis has nothing to do: the other gets the whole limit.
        SyncResult r;
        r.alpha = x_idle ? 0.0 : kPi / 2.0;
        r.sin_a = x_idle ? 0.0 : 1.0;
        r.cos_a = x_idle ? 1.0 : 0.0;
        r.synchronised = true;
        r.waits = !(x_idle && y_idle);
        return r;
    }
    SyncResult best_wait;
    double best_wait_time = std::numeric_limits<double>::infinity();
    SyncResult best_any;
    double best_any_time = std::numeric_limits<double>::infinity();
    // Search variable s = sin(alpha) in (0, 1), c = sqrt(1 - s^2) (no sin/cos in the loop).
    // h = t_x - t_y is non-increasing in s; it is solved by
    // regula falsi with the Illinois modification inside the bracket [0, 1], falling back
    // to bisection when a step would not shrink the bracket enough.
    const double ax = lim.max_acc_x_m_s2, ay = lim.max_acc_y_m_s2;
    const double vx = lim.max_vel_x_m_s, vy = lim.max_vel_y_m_s;
    // First guess: equal rest-to-rest times, |d_x| / (A_x s) = |d_y| / (A_y c), with the
    // distance counted from where the start velocity would stop.
    const double ex = std::abs(px.d - 0.5 * px.v0 * std::abs(px.v0) / ax) / ax + 1e-12;
    const double ey = std::abs(py.d - 0.5 * py.v0 * std::abs(py.v0) / ay) / ay + 1e-12;
    double s = std::clamp(ex / std::sqrt(ex * ex + ey * ey), 0.02, 0.98);
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double s_lo = 0.0, h_lo = kInf, s_hi = 1.0, h_hi = -kInf;
    int last = 0; // -1: the low end was replaced last, +1: the high end
    const int iters = std::clamp(opt.max_iterations, 1, kMaxBisection);
    int i = 0;
    for (; i < iters; ++i) {
        const double c = std::sqrt(std::max(0.0, 1.0 - s * s));
        const double tx = axis_time(px, ax * s, vx * s);
        const double ty = axis_time(py, ay * c, vy * c);
        const SyncResult cur{0.0, s, c, tx, ty, i + 1, false, false};
        if (std::abs(tx - ty) <= opt.sync_tolerance_s) {
            SyncResult r = cur;
            r.synchronised = true;
            return r;
        }
        const double m = std::max(tx, ty);
        if (m < best_any_time) {
            best_any_time = m;
            best_any = cur;
        }
        const bool wait_ok = tx < ty ? px.v1 == 0.0 : py.v1 == 0.0;
        if (wait_ok && m < best_wait_time) {
            best_wait_time = m;
            best_wait = cur;
        }
        const double h = tx - ty; // +-inf when a split cap is below a final velocity
        if (h > 0.0) {            // x slower: it needs a larger share
            if (last == -1)
                h_hi *= 0.5;
            s_lo = s;
            h_lo = h;
            last = -1;
        } else {
            if (last == 1)
                h_lo *= 0.5;
            s_hi = s;
            h_hi = h;
            last = 1;
        }
        const double w = s_hi - s_lo;
        if (w < 1e-12)
            break;
        double next = s_lo + 0.5 * w;
        if (std::isfinite(h_lo) && std::isfinite(h_hi)) {
            const double rf = s_lo + w * h_lo / (h_lo - h_hi);
            if (rf > s_lo + 0.02 * w && rf < s_hi - 0.02 * w)
                next = rf;
        }
        s = next;
    }
    // Rescue for non-monotone axis times (a start above the split velocity cap brakes at the
    // split acceleration, so a larger share can make an axis slower): scan alpha coarsely
    // for other sign changes of t_x - t_y and bisect each; keep the fastest synchronised one.
    {
        auto eval = [&](double a, SyncResult &r) {
            r.alpha = a;
            r.sin_a = std::sin(a);
            r.cos_a = std::cos(a);
            r.tx = detail::time_1d(px.d, px.v0, px.v1, lim.max_acc_x_m_s2 * r.sin_a,
                                   lim.max_vel_x_m_s * r.sin_a, true);
            r.ty = detail::time_1d(py.d, py.v0, py.v1, lim.max_acc_y_m_s2 * r.cos_a,
                                   lim.max_vel_y_m_s * r.cos_a, true);
            return r.tx - r.ty;
        };
        constexpr int kScan = 32;
        SyncResult found;
        double found_time = std::numeric_limits<double>::infinity();
        SyncResult prev;
        double g_prev = eval(0.5 * kPi / (kScan + 1), prev);
        for (int k = 2; k <= kScan; ++k) {
            SyncResult cur;
            const double g = eval(0.5 * kPi * k / (kScan + 1), cur);
            i += 1;
            if ((g_prev > 0.0) != (g > 0.0)) {
                SyncResult lo = prev, hi = cur; // g(lo) and g(hi) have opposite signs
                const bool lo_pos = g_prev > 0.0;
                for (int j = 0; j < 30; ++j) {
                    SyncResult mid;
                    const double gm = eval(0.5 * (lo.alpha + hi.alpha), mid);
                    i += 1;
                    if (std::abs(gm) <= opt.sync_tolerance_s) {
                        const double m = std::max(mid.tx, mid.ty);
                        if (m < found_time) {
                            found_time = m;
                            found = mid;
                        }
                        break;
                    }
                    if ((gm > 0.0) == lo_pos)
                        lo = mid;
                    else
                        hi = mid;
                }
            }
            prev = cur;
            g_prev = g;
        }
        if (found_time < std::numeric_limits<double>::infinity()) {
            found.synchronised = true;
            found.iterations = i;
            return found;
        }
    }
    if (best_wait_time < std::numeric_limits<double>::infinity()) {
        best_wait.synchronised = true;
        best_wait.waits = true;
        best_wait.iterations = i;
        return best_wait;
    }
    best_any.iterations = i;
    return best_any;
}

void check_limits(const Limits2D &l)
{
    const double v[] = {l.max_acc_x_m_s2, l.max_acc_y_m_s2,     l.max_vel_x_m_s,
                        l.max_vel_y_m_s,  l.max_ang_acc_rad_s2, l.max_ang_vel_rad_s};
    for (double x : v) {
        if (!(x > 0.0) || !std::isfinite(x)) {
            throw std::invalid_argument("trajectory_2d: every limit must be > 0 and finite");
        }
    }
}

} // namespace

const char *to_string(SyncStatus s)
{
    switch (s) {
    case SyncStatus::Synchronised:
        return "synchronised";
    case SyncStatus::SynchronisedAxisWaits:
        return "synchronised_axis_waits";
    case SyncStatus::FallbackReducedFinalVelocity:
        return "fallback_reduced_final_velocity";
    case SyncStatus::Unsynchronised:
        return "unsynchronised";
    }
    return "?";
}

Trajectory2D trajectory_2d(const State2D &start, const State2D &goal, const Limits2D &lim,
                           const Trajectory2DOptions &opt)
{
    check_limits(lim);
    Trajectory2D tr;
    tr.start = start;
    const Eigen::Vector2d d = goal.pos_m - start.pos_m;
    Eigen::Vector2d v1 = goal.vel_m_s;
    // A final velocity outside the velocity ellipse cannot be reached by any split: scale it
    // onto (just inside) the ellipse.
    const double ex = v1.x() / lim.max_vel_x_m_s, ey = v1.y() / lim.max_vel_y_m_s;
    const double e = std::sqrt(ex * ex + ey * ey);
    constexpr double kInside = 0.999;
    if (e > kInside) {
        v1 *= kInside / e;
        tr.final_velocity_clamped = true;
    }

    AxisProblem px{d.x(), start.vel_m_s.x(), v1.x()};
    AxisProblem py{d.y(), start.vel_m_s.y(), v1.y()};
    SyncResult sr = synchronise(px, py, lim, opt);
    int total_iterations = sr.iterations;
    tr.sync = sr.waits ? SyncStatus::SynchronisedAxisWaits : SyncStatus::Synchronised;
    if (!sr.synchronised) {
        tr.sync = SyncStatus::Unsynchronised;
        if (opt.fallback == SyncFallback::ReduceFinalVelocity) {
            for (double scale : {0.5, 0.0}) {
                AxisProblem qx{px.d, px.v0, px.v1 * scale};
                AxisProblem qy{py.d, py.v0, py.v1 * scale};
                SyncResult r = synchronise(qx, qy, lim, opt);
                total_iterations += r.iterations;
                if (r.synchronised) {
                    sr = r;
                    px = qx;
                    py = qy;
                    tr.final_vel_scale = scale;
                    tr.sync = SyncStatus::FallbackReducedFinalVelocity;
                    break;
                }
            }
        }
    }
    tr.iterations = total_iterations;
    tr.alpha_rad = std::atan2(sr.sin_a, sr.cos_a);
    // Profiles at the chosen split. An axis with (almost) no share only happens when it has
    // nothing to do; keep its limit positive.
    constexpr double kMinShare = 1e-9;
    const double sa = std::max(sr.sin_a, kMinShare);
    const double ca = std::max(sr.cos_a, kMinShare);
    tr.x = trajectory_1d(px.d, px.v0, px.v1, lim.max_acc_x_m_s2 * sa, lim.max_vel_x_m_s * sa);
    tr.y = trajectory_1d(py.d, py.v0, py.v1, lim.max_acc_y_m_s2 * ca, lim.max_vel_y_m_s * ca);
    tr.translation_time_s = std::max(tr.x.total_time_s, tr.y.total_time_s);

    // Rotation fitted inside the translation time, from angular velocity to angular velocity.
    const double dth = wrap_angle(goal.angle_rad - start.angle_rad);
    const double w0 = start.ang_vel_rad_s;
    const double w1 = std::clamp(goal.ang_vel_rad_s, -lim.max_ang_vel_rad_s, lim.max_ang_vel_rad_s);
    const double amax = lim.max_ang_acc_rad_s2;
    const double wmax = lim.max_ang_vel_rad_s;
    const double T = tr.translation_time_s;
    double f_lo = std::clamp(opt.min_rot_acc_factor, 1e-3, 1.0);
    double factor = f_lo;
    if (detail::time_1d(dth, w0, w1, amax * f_lo, wmax, false) <= T) {
        factor = f_lo; // the gentlest rotation fits (the common case)
    } else if (detail::time_1d(dth, w0, w1, amax, wmax, false) > T) {
        factor = 1.0;
        tr.rotation_fits = false;
    } else {
        double f_hi = 1.0; // invariant: f_hi fits, f_lo does not
        for (int i = 0; i < opt.rot_iterations; ++i) {
            const double f = 0.5 * (f_lo + f_hi);
            if (detail::time_1d(dth, w0, w1, amax * f, wmax, false) <= T) {
                f_hi = f;
            } else {
                f_lo = f;
            }
        }
        factor = f_hi;
    }
    tr.rot_acc_factor = factor;
    tr.rot = trajectory_1d(dth, w0, w1, amax * factor, wmax);
    tr.total_time_s = std::max(T, tr.rot.total_time_s);
    return tr;
}

State2D Trajectory2D::state_at(double t_s) const
{
    const State1D sx = x.state_at(t_s);
    const State1D sy = y.state_at(t_s);
    const State1D sr = rot.state_at(t_s);
    State2D s;
    s.pos_m = start.pos_m + Eigen::Vector2d(sx.pos_m, sy.pos_m);
    s.vel_m_s = Eigen::Vector2d(sx.vel_m_s, sy.vel_m_s);
    s.angle_rad = wrap_angle(start.angle_rad + sr.pos_m);
    s.ang_vel_rad_s = sr.vel_m_s;
    return s;
}

Command2D Trajectory2D::next_command(double frame_s) const
{
    Command2D c;
    const State1D sx = x.state_at(frame_s);
    const State1D sy = y.state_at(frame_s);
    const State1D sr = rot.state_at(frame_s);
    c.vel_m_s = Eigen::Vector2d(sx.vel_m_s, sy.vel_m_s);
    c.ang_vel_rad_s = sr.vel_m_s;
    if (frame_s > 0.0) {
        c.acc_m_s2 = (c.vel_m_s - start.vel_m_s) / frame_s;
        c.ang_acc_rad_s2 = (c.ang_vel_rad_s - start.ang_vel_rad_s) / frame_s;
    }
    return c;
}

} // namespace skuba::ai
