// Test-only reference: Trajectory_2D as it was before the split search was made cheaper
// (host_ai/control/trajectory_2d.cpp at the commit that added this file), kept to compare
// the new search against on many random cases. Not built into the library.
#include "tests/unit/host_ai/control/trajectory_2d_reference.hpp"

#include "host_ai/control/bang_bang.hpp"

#include "common/constants.hpp"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace skuba::ai::reference {
namespace {

using detail::kInf;

constexpr int kMaxSearch = 40;
// Bound on |u| (u = log tan alpha relative to the first guess, which lies within e^+-30):
// shares down to about 1e-13.
constexpr double kUBound = 60.0;

struct AxisProblem {
    double d, v0, v1;
};

struct SyncResult {
    double sin_a = std::sqrt(0.5);
    double cos_a = std::sqrt(0.5);
    double tx = 0.0; // minimum times at the split
    double ty = 0.0;
    double t_common = 0.0; // common arrival time when slowed
    int iterations = 0;
    bool synchronised = false;
    bool x_slowed = false, y_slowed = false;
};

// Minimum time of one axis at a split limit (+inf when its final velocity exceeds the cap).
SKUBA_BB_INLINE double axis_time(const AxisProblem &p, double a, double v)
{
    if (std::abs(p.v1) > v)
        return kInf;
    return detail::solve_shape(p.d, p.v0, p.v1, a, v).total();
}

// exp(u) for the search variable. Only its smoothness and monotonicity matter (the split
// it gives is checked on the axes' times), so for |u| <= 8, where the search spends its
// steps, it is (degree-7 Taylor polynomial of u/32)^32, five squarings: relative error
// below 2e-8, no library call.
SKUBA_BB_INLINE double exp_search(double u)
{
    if (!(std::abs(u) <= 8.0))
        return std::exp(u);
    const double x = u * (1.0 / 32.0);
    double e =
        1.0 +
        x * (1.0 +
             x * (0.5 + x * (1.0 / 6.0 +
                             x * (1.0 / 24.0 + x * (1.0 / 120.0 + x * (1.0 / 720.0 + x * (1.0 / 5040.0)))))));
    e *= e;
    e *= e;
    e *= e;
    e *= e;
    e *= e;
    return e;
}

// log(x) for the search's bounds and guidance, without the library call for positive
// normal x: x = 2^e m with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh((m - 1)/(m + 1)) to
// z^11 (|z| <= 0.172: absolute error below 1e-10).
SKUBA_BB_INLINE double log_search(double x)
{
    if (!(x >= std::numeric_limits<double>::min() && x <= std::numeric_limits<double>::max()))
        return std::log(x);
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    int e = static_cast<int>((b >> 52) & 0x7ff) - 1023;
    b = (b & ((std::uint64_t{1} << 52) - 1)) | (std::uint64_t{1023} << 52);
    double m;
    std::memcpy(&m, &b, sizeof m);
    if (m > 1.4142135623730951) {
        m *= 0.5;
        ++e;
    }
    const double z = (m - 1.0) / (m + 1.0), z2 = z * z;
    const double l =
        2.0 * z *
        (1.0 + z2 * (1.0 / 3.0 + z2 * (1.0 / 5.0 + z2 * (1.0 / 7.0 + z2 * (1.0 / 9.0 + z2 * (1.0 / 11.0))))));
    return static_cast<double>(e) * 0.69314718055994531 + l;
}

struct Eval {
    double u, g, s, c, tx, ty;
};

// The earliest duration both axes can reach their end states in, at the split (s, c).
double earliest_common(const AxisProblem &px, const AxisProblem &py, const Limits2D &lim, double s, double c,
                       double tx, double ty)
{
    if (!std::isfinite(tx) || !std::isfinite(ty))
        return kInf;
    const detail::Arrival fx =
        detail::arrival_times(px.d, px.v0, px.v1, lim.max_acc_x_m_s2 * s, lim.max_vel_x_m_s * s);
    const detail::Arrival fy =
        detail::arrival_times(py.d, py.v0, py.v1, lim.max_acc_y_m_s2 * c, lim.max_vel_y_m_s * c);
    double t = std::max(tx, ty);
    for (int k = 0; k < 6; ++k) { // each set has at most two pieces: a few rounds settle it
        const double t1 = fy.earliest_from(fx.earliest_from(t));
        if (t1 == t)
            break;
        t = t1;
    }
    return t;
}

// Finds the split s = sin(alpha), c = cos(alpha) with t_x = t_y. t_x is non-increasing and
// t_y non-decreasing in alpha when the start is within the split caps (larger limits never
// make an axis slower). The search variable is u = log tan(alpha) (relative to the first
// guess) and the function g(u) = log(t_x / t_y): an axis limited by its acceleration from
// rest has log t = const - 1/2 log(share), one limited by its cruise const - log(share), so
// g is nearly linear and a safeguarded secant / Illinois regula falsi on it needs few
// steps from the rest-to-rest first guess. The search stays inside the splits whose caps
// admit both final velocities. When the minimum times jump (erratum 7) the bracket closes
// on the jump without |t_x - t_y| getting within the tolerance; then the faster axis is
// slowed to the earliest common arrival time (candidates below).
SyncResult synchronise(const AxisProblem &px, const AxisProblem &py, const Limits2D &lim,
                       const Trajectory2DOptions &opt, bool slow_faster_axis)
{
    const bool x_idle = px.d == 0.0 && px.v0 == 0.0 && px.v1 == 0.0;
    const bool y_idle = py.d == 0.0 && py.v0 == 0.0 && py.v1 == 0.0;
    if (x_idle || y_idle) {
        // One axis has nothing to do: the other gets the whole limit; the idle one stays.
        SyncResult r;
        r.sin_a = x_idle ? 0.0 : 1.0;
        r.cos_a = x_idle ? 1.0 : 0.0;
        r.synchronised = true;
        return r;
    }
    const double ax = lim.max_acc_x_m_s2, ay = lim.max_acc_y_m_s2;
    const double vx = lim.max_vel_x_m_s, vy = lim.max_vel_y_m_s;
    // First guess: equal rest-to-rest times, |d_x| / (A_x s) = |d_y| / (A_y c), with the
    // distance counted from where the start velocity would stop. u is log tan(alpha)
    // relative to it: u = 0 at w0 = tan(alpha_0).
    const double ex = std::abs(px.d - 0.5 * px.v0 * std::abs(px.v0) / ax) / ax + 1e-12;
    const double ey = std::abs(py.d - 0.5 * py.v0 * std::abs(py.v0) / ay) / ay + 1e-12;
    const double w0 = ex / ey;
    // Splits whose caps admit the final velocities: s >= |v1x|/vx, c >= |v1y|/vy, with a
    // margin above the relative error of exp_search (2e-8), so that the split evaluated
    // at a bound still admits its final velocity.
    const double s_min = std::abs(px.v1) / vx * (1.0 + 1e-7);
    const double c_min = std::abs(py.v1) / vy * (1.0 + 1e-7);
    const double u_min =
        s_min > 0.0 ? log_search(s_min / (w0 * std::sqrt(std::max(1e-300, 1.0 - s_min * s_min)))) : -kUBound;
    double u_max =
        c_min > 0.0 ? log_search(std::sqrt(std::max(1e-300, 1.0 - c_min * c_min)) / (c_min * w0)) : kUBound;
    if (u_max < u_min)
        u_max = u_min; // final velocity on the ellipse: a single split
    SyncResult r;
    // w = tan(alpha) = exp(u); g = log(t_x / t_y) is 2 atanh((q - 1)/(q + 1)) from four
    // terms of its series near q = 1 (only the search's guidance depends on it, the result
    // is checked on t_x - t_y itself).
    double w_cur = 0.0, u_cur = 0.0;
    auto eval = [&](double u) {
        if (u != u_cur)
            w_cur = w0 * exp_search(u);
        u_cur = u;
        const double c = 1.0 / std::sqrt(1.0 + w_cur * w_cur);
        const double s = w_cur * c;
        const double tx = axis_time(px, ax * s, vx * s);
        const double ty = axis_time(py, ay * c, vy * c);
        const double q = tx / ty;
        double g;
        if (q > 0.6 && q < 1.6) {
            const double z = (q - 1.0) / (q + 1.0), z2 = z * z;
            g = 2.0 * z * (1.0 + z2 * (1.0 / 3.0 + z2 * (0.2 + z2 * (1.0 / 7.0))));
        } else {
            g = log_search(q);
        }
        return Eval{u, g, s, c, tx, ty};
    };
    w_cur = w0;
    u_cur = 0.0;
    double u = std::clamp(0.0, u_min, u_max);
    Eval lo{u_min, kInf, 0, 0, kInf, 0}, hi{u_max, -kInf, 0, 0, 0, kInf}; // g(lo) > 0 > g(hi)
    bool have_lo = false, have_hi = false;
    Eval prev{}, cur{};
    bool have_prev = false;
    int last = 0; // -1: the low end was replaced last, +1: the high end
    const int iters = std::clamp(opt.max_iterations, 1, kMaxSearch);
    int i = 0;
    for (; i < iters; ++i) {
        cur = eval(u);
        if (std::abs(cur.tx - cur.ty) <= opt.sync_tolerance_s) {
            r.sin_a = cur.s;
            r.cos_a = cur.c;
            r.tx = cur.tx;
            r.ty = cur.ty;
            r.t_common = std::max(cur.tx, cur.ty);
            r.iterations = i + 1;
            r.synchronised = true;
            return r;
        }
        double g_lo = lo.g, g_hi = hi.g;
        if (cur.g > 0.0) { // x slower: it needs a larger share
            if (last == -1)
                g_hi *= 0.5;
            lo = cur;
            g_lo = cur.g;
            have_lo = true;
            last = -1;
        } else {
            if (last == 1)
                g_lo *= 0.5;
            hi = cur;
            g_hi = cur.g;
            have_hi = true;
            last = 1;
        }
        // A bracket this narrow moves the times by well under the tolerance (|dg/du| is
        // about 1/2 to 1): the minimum times jump here.
        const double w = hi.u - lo.u;
        if (w * std::max(cur.tx, cur.ty) < 0.5 * opt.sync_tolerance_s)
            break;
        double next;
        if (have_lo && have_hi && std::isfinite(g_lo) && std::isfinite(g_hi)) {
            // Secant through the last two points when it stays inside the bracket, else
            // Illinois regula falsi, else bisection.
            next = kInf;
            if (have_prev && std::isfinite(prev.g) && cur.g != prev.g)
                next = cur.u - cur.g * (cur.u - prev.u) / (cur.g - prev.g);
            if (!(next > lo.u && next < hi.u))
                next = lo.u + w * g_lo / (g_lo - g_hi);
            if (!(next > lo.u && next < hi.u))
                next = lo.u + 0.5 * w;
            lo.g = g_lo;
            hi.g = g_hi;
        } else {
            // Not bracketed yet: secant through the last two points, or slope -3/4 (between the
            // acceleration-limited -1/2 and the cruise-limited -1), then kept inside the bounds.
            double slope = -0.75;
            if (have_prev && std::isfinite(prev.g) && std::isfinite(cur.g) && cur.u != prev.u) {
                const double sl = (cur.g - prev.g) / (cur.u - prev.u);
                if (sl < -0.05 && sl > -20.0)
                    slope = sl;
            }
            next = std::isfinite(cur.g) ? cur.u - 1.05 * cur.g / slope : lo.u + 0.5 * w;
            // Strictly inside the bounds (progress), but not held a fixed share of the bound
            // interval away from the last point: with the bounds at +-60 that forced the first
            // step to 0.6, past the root of most rest-to-rest cases.
            const double margin = std::min(0.01 * w, 1e-4);
            next = std::clamp(next, lo.u + margin, hi.u - margin);
        }
        prev = cur;
        have_prev = true;
        u = next;
    }
    // The minimum times did not meet: a jump (or a bound). Candidates: the bracket ends, where
    // the faster axis is slowed to the earliest common arrival time, and, when the slower
    // axis' minimum time T_s falls into the faster axis' gap (b_f, c_f) there, the first split
    // towards the fast axis where it no longer does: moving share to the fast axis widens
    // its gap's edges outwards (b_f grows, c_f falls) while T_s grows, so
    // phi = min(T_s - b_f, c_f - T_s) falls through zero once, and there both arrive at T_s.
    int evals = i + (i < iters ? 1 : 0);
    struct Cand {
        double s, c, tx, ty, t;
    };
    Cand best{cur.s, cur.c, cur.tx, cur.ty, kInf};
    auto consider = [&](double s_, double c_, double tx_, double ty_) {
        const double t =
            slow_faster_axis ? earliest_common(px, py, lim, s_, c_, tx_, ty_) : std::max(tx_, ty_);
        if (t < best.t)
            best = Cand{s_, c_, tx_, ty_, t};
        return t;
    };
    if (!have_lo && !have_hi)
        consider(cur.s, cur.c, cur.tx, cur.ty);
    for (int side = 0; side < 2; ++side) {
        const bool x_slow = side == 0; // the low end: x slower
        if (!(x_slow ? have_lo : have_hi))
            continue;
        const Eval &e = x_slow ? lo : hi;
        const double t_end = consider(e.s, e.c, e.tx, e.ty);
        if (!slow_faster_axis || !(t_end > std::max(e.tx, e.ty) + opt.sync_tolerance_s))
            continue;
        // phi(u) = T_slow(u) - first_end_fast(u): > 0 at the bracket end.
        auto phi = [&](double uu, Eval &out) {
            out = eval(uu);
            const detail::Arrival f = x_slow
                                          ? detail::arrival_times(py.d, py.v0, py.v1, ay * out.c, vy * out.c)
                                          : detail::arrival_times(px.d, px.v0, px.v1, ax * out.s, vx * out.s);
            ++evals;
            const double t_slow = x_slow ? out.tx : out.ty;
            return std::min(t_slow - f.first_end, f.second_begin - t_slow);
        };
        Eval ea = e, eb{};
        double pa = kInf;
        double pb = phi(x_slow ? u_min : u_max, eb);
        if (!(pb <= 0.0))
            continue; // the window never opens wide enough on this side
        int last_end = 0;
        for (int k = 0; k < 16 && std::abs(eb.u - ea.u) * std::max(eb.tx, eb.ty) > 0.5 * opt.sync_tolerance_s;
             ++k) {
            double next = std::isfinite(pa) && std::isfinite(pb) ? ea.u + (eb.u - ea.u) * pa / (pa - pb)
                                                                 : 0.5 * (ea.u + eb.u);
            const double lo_u = std::min(ea.u, eb.u), hi_u = std::max(ea.u, eb.u);
            if (!(next > lo_u && next < hi_u))
                next = 0.5 * (ea.u + eb.u);
            Eval em{};
            const double pm = phi(next, em);
            if (pm > 0.0) {
                ea = em;
                pa = pm;
                if (last_end == -1)
                    pb *= 0.5;
                last_end = -1;
            } else {
                eb = em;
                pb = pm;
                if (last_end == 1)
                    pa *= 0.5;
                last_end = 1;
            }
        }
        consider(eb.s, eb.c, eb.tx, eb.ty);
    }
    r.iterations = evals;
    r.sin_a = best.s;
    r.cos_a = best.c;
    r.tx = best.tx;
    r.ty = best.ty;
    r.t_common = best.t;
    if (slow_faster_axis && std::isfinite(best.t)) {
        r.synchronised = true;
        r.x_slowed = best.t > best.tx;
        r.y_slowed = best.t > best.ty;
    }
    return r;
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

Trajectory2D trajectory_2d_reference(const State2D &start, const State2D &goal, const Limits2D &lim,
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
    const bool slow = opt.fallback == SyncFallback::SlowFasterAxis;
    SyncResult sr = synchronise(px, py, lim, opt, slow);
    int total_iterations = sr.iterations;
    tr.sync = sr.x_slowed || sr.y_slowed ? SyncStatus::SynchronisedSlowedAxis : SyncStatus::Synchronised;
    if (!sr.synchronised) {
        tr.sync = SyncStatus::Unsynchronised;
        if (opt.fallback == SyncFallback::ReduceFinalVelocity) {
            for (double scale : {0.5, 0.0}) {
                AxisProblem qx{px.d, px.v0, px.v1 * scale};
                AxisProblem qy{py.d, py.v0, py.v1 * scale};
                SyncResult q = synchronise(qx, qy, lim, opt, false);
                total_iterations += q.iterations;
                if (q.synchronised) {
                    sr = q;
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
    tr.x_slowed = sr.x_slowed;
    tr.y_slowed = sr.y_slowed;
    tr.split_sin = sr.sin_a;
    tr.split_cos = sr.cos_a;
    // Profiles at the chosen split. An axis with (almost) no share only happens when it has
    // nothing to do; keep its limit positive.
    constexpr double kMinShare = 1e-9;
    const double sa = std::max(sr.sin_a, kMinShare);
    const double ca = std::max(sr.cos_a, kMinShare);
    const double axs = lim.max_acc_x_m_s2 * sa, vxs = lim.max_vel_x_m_s * sa;
    const double ays = lim.max_acc_y_m_s2 * ca, vys = lim.max_vel_y_m_s * ca;
    tr.x = detail::profile_from_shape(
        sr.x_slowed ? detail::solve_fixed_time(px.d, px.v0, px.v1, axs, vxs, sr.t_common)
                    : detail::solve_shape(px.d, px.v0, px.v1, axs, vxs),
        px.v0, px.v1, vxs);
    tr.y = detail::profile_from_shape(
        sr.y_slowed ? detail::solve_fixed_time(py.d, py.v0, py.v1, ays, vys, sr.t_common)
                    : detail::solve_shape(py.d, py.v0, py.v1, ays, vys),
        py.v0, py.v1, vys);
    tr.translation_time_s = std::max(tr.x.total_time_s, tr.y.total_time_s);

    // Rotation fitted inside the translation time, from angular velocity to angular velocity.
    double dth = goal.angle_rad - start.angle_rad;
    if (!(dth <= kPi && dth > -kPi))
        dth = wrap_angle(dth);
    const double w0 = start.ang_vel_rad_s;
    const double w1 = std::clamp(goal.ang_vel_rad_s, -lim.max_ang_vel_rad_s, lim.max_ang_vel_rad_s);
    const double amax = lim.max_ang_acc_rad_s2;
    const double wmax = lim.max_ang_vel_rad_s;
    const double T = tr.translation_time_s;
    double f_lo = std::clamp(opt.min_rot_acc_factor, 1e-3, 1.0);
    double factor = f_lo;
    detail::Shape rot = detail::solve_shape(dth, w0, w1, amax * f_lo, wmax);
    if (rot.total() <= T) {
        factor = f_lo; // the gentlest rotation fits (the common case)
    } else {
        rot = detail::solve_shape(dth, w0, w1, amax, wmax);
        factor = 1.0;
        if (rot.total() > T) {
            tr.rotation_fits = false;
        } else {
            double f_hi = 1.0; // invariant: f_hi fits, f_lo does not
            for (int i = 0; i < opt.rot_iterations; ++i) {
                const double f = 0.5 * (f_lo + f_hi);
                const detail::Shape sh = detail::solve_shape(dth, w0, w1, amax * f, wmax);
                if (sh.total() <= T) {
                    f_hi = f;
                    rot = sh;
                } else {
                    f_lo = f;
                }
            }
            factor = f_hi;
        }
    }
    tr.rot_acc_factor = factor;
    tr.rot = detail::profile_from_shape(rot, w0, w1, wmax);
    tr.total_time_s = std::max(T, tr.rot.total_time_s);
    return tr;
}

} // namespace skuba::ai::reference
