// An independent brute-force minimum-time solver for the 1D problem, used only by tests.
//
// It does not use the bang-bang switching formulas. For a duration T, the velocity
// functions with v(0) = u0, v(T) = v1, |v'| <= A and |v| <= V form a convex set, and the
// distance is linear in v, so the reachable distances are an interval [x_min(T), x_max(T)]
// whose ends are the integrals of the pointwise envelopes
//   v_up(t) = min(u0 + A t, V, v1 + A (T - t)),   v_dn(t) = max(u0 - A t, -V, v1 - A (T - t))
// (integrated exactly as piecewise-linear functions). The minimum time is the smallest
// T >= |v1 - u0| / A with x_min(T) <= D <= x_max(T); it is searched numerically: a dense
// scan of T for sign changes of x_max - D and x_min - D, each refined by bisection.
// The feasible set of T can have gaps (nonzero v1), which is why this is not a bisection
// on T. A start above the cap is, by definition of the problem, first braked at -A to the
// cap; that preamble is applied here in the same way.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace skuba::ai::test {

class BruteForce1D {
public:
    BruteForce1D(double d, double v0, double v1, double a, double v_cap)
        : a_(a), vc_(v_cap), v1_(std::clamp(v1, -v_cap, v_cap))
    {
        u0_ = v0;
        d_ = d;
        if (std::abs(v0) > v_cap) {
            const double s = v0 > 0 ? 1.0 : -1.0;
            pre_s_ = (std::abs(v0) - v_cap) / a;
            u0_ = s * v_cap;
            d_ -= 0.5 * (v0 + u0_) * pre_s_;
        }
    }

    double x_max(double T) const { return envelope(T, +1.0); }
    double x_min(double T) const { return -BruteForce1D(-d_, -u0_, -v1_, a_, vc_).envelope(T, +1.0); }

    bool feasible(double T, double tol) const
    {
        if (T < std::abs(v1_ - u0_) / a_ - 1e-12)
            return false;
        return x_min(T) <= d_ + tol && x_max(T) >= d_ - tol;
    }

    // Minimum total time (including the brake-to-cap preamble).
    double min_time(int scan_points = 3000) const
    {
        const double t0 = std::abs(v1_ - u0_) / a_;
        const double tol = 1e-10 * (1.0 + std::abs(d_));
        if (feasible(t0, tol))
            return pre_s_ + t0;
        // A crude but safe upper bound: stop, travel rest to rest, accelerate to v1.
        const double stop_pos = u0_ * std::abs(u0_) / (2 * a_);
        const double launch_pos = d_ - v1_ * std::abs(v1_) / (2 * a_);
        const double l = std::abs(launch_pos - stop_pos);
        const double t_ub = std::abs(u0_) / a_ + 2 * std::sqrt(l / a_) + l / vc_ + std::abs(v1_) / a_ + 1.0;
        double best = std::numeric_limits<double>::infinity();
        auto f_up = [&](double T) { return x_max(T) - d_; };
        auto f_dn = [&](double T) { return x_min(T) - d_; };
        double prev_t = t0;
        double prev_up = f_up(t0), prev_dn = f_dn(t0);
        for (int i = 1; i <= scan_points; ++i) {
            const double t = t0 + (t_ub - t0) * i / scan_points;
            const double up = f_up(t), dn = f_dn(t);
            if ((prev_up < 0) != (up < 0))
                consider(refine(f_up, prev_t, t), tol, best);
            if ((prev_dn < 0) != (dn < 0))
                consider(refine(f_dn, prev_t, t), tol, best);
            if (best < std::numeric_limits<double>::infinity())
                break; // first interval found
            prev_t = t;
            prev_up = up;
            prev_dn = dn;
        }
        return pre_s_ + best;
    }

private:
    // Integral over [0, T] of min(u0 + A t, V, v1 + A (T - t)) for sign = +1.
    double envelope(double T, double /*sign*/) const
    {
        if (T <= 0)
            return 0.0;
        auto v = [&](double t) { return std::min({u0_ + a_ * t, vc_, v1_ + a_ * (T - t)}); };
        std::array<double, 5> bp = {0.0, T, (vc_ - u0_) / a_, T - (vc_ - v1_) / a_,
                                    (v1_ - u0_ + a_ * T) / (2 * a_)};
        for (double &b : bp)
            b = std::clamp(b, 0.0, T);
        std::sort(bp.begin(), bp.end());
        double sum = 0.0;
        for (std::size_t i = 0; i + 1 < bp.size(); ++i) {
            const double w = bp[i + 1] - bp[i];
            if (w > 0)
                sum += 0.5 * w * (v(bp[i]) + v(bp[i + 1]));
        }
        return sum;
    }

    template <class F> static double refine(F f, double lo, double hi)
    {
        const bool lo_neg = f(lo) < 0;
        for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
            const double mid = 0.5 * (lo + hi);
            if ((f(mid) < 0) == lo_neg)
                lo = mid;
            else
                hi = mid;
        }
        return hi;
    }

    void consider(double T, double tol, double &best) const
    {
        // Try the root and a hair either side (the root may be an interval's closing end).
        for (double t : {T, T - 1e-12, T + 1e-12}) {
            if (t >= 0 && t < best && feasible(t, 1e-9 * (1.0 + std::abs(d_)) + tol))
                best = t;
        }
    }

    double a_, vc_, v1_;
    double u0_ = 0.0, d_ = 0.0, pre_s_ = 0.0;
};

} // namespace skuba::ai::test
