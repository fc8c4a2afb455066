#include "host_ai/control/trajectory_2d.hpp"

#include "host_ai/control/bang_bang.hpp"

#include "common/constants.hpp"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>

#if defined(__SSE2__) && !defined(SKUBA_TRAJ_2D_SCALAR)
#include <emmintrin.h>
#endif

namespace skuba::ai {
namespace {

using detail::kInf;

#if defined(__GNUC__)
#define SKUBA_BB_LAMBDA_INLINE __attribute__((always_inline))
#else
#define SKUBA_BB_LAMBDA_INLINE
#endif

constexpr int kMaxSearch = 40;
// |g_lo - g_hi| over the bracket's width above which it may hold a jump (g's slope is
// about 1/2 to 1 away from one; only then are the jump splits formed and looked up).
constexpr double kJumpSlope = 3.0;
// The window search's first probe, this far in u from the bracket end.
constexpr double kWindowProbe = 0.0625;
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

// One axis of the split search: its problem and its whole limits.
struct SearchAxis {
    double d, v0, v1;
    double a_full, v_full; // the axis' whole limits

    SearchAxis(const AxisProblem &p, double a, double v) : d(p.d), v0(p.v0), v1(p.v1), a_full(a), v_full(v) {}

    // Minimum time at the share `share` of the limits (1/share given): the closed form of
    // detail::solve_shape(...).total() (same cases, the same result up to rounding), +inf
    // when the final velocity exceeds the cap. With kSlope, also dT/d(log share) in
    // `slope` (a, V and the capped start scale with the share; the search's Newton step).
    // (The search's form where SSE2 is missing.)
    template <bool kSlope = false>
    SKUBA_BB_INLINE double time(double share, double inv_share, double *slope = nullptr) const
    {
        const double v = v_full * share;
        if (std::abs(v1) > v)
            return kInf;
        const double a = a_full * share;
        const double inv_a = inv_share / a_full;
        double dist = d, u = v0, brake = 0.0;
        double q_brake = 0.0, q_u = 0.0, q_dist = 0.0; // derivatives by log share
        if (std::abs(v0) > v) {
            // A start above the cap brakes first at full deceleration to the cap.
            brake = (std::abs(v0) - v) * inv_a;
            u = v0 > 0.0 ? v : -v;
            dist -= (v0 + u) * 0.5 * brake;
            q_brake = -std::abs(v0) * inv_a;
            q_u = u;
            q_dist = -0.5 * (q_u * brake + (v0 + u) * q_brake);
        }
        const double s = u + v1, rn = s * 0.5 * std::abs(v1 - u), hs = 0.5 * (u * u + v1 * v1);
        // Direction (detail::direction): up when the distance exceeds the direct ramp's.
        const double ramp_dist = rn * inv_a;
        const bool up = dist > ramp_dist || (!(dist < ramp_dist) && s >= 0.0);
        const double sgn = up ? 1.0 : -1.0;
        const double dd = sgn * dist, u0 = sgn * u, u1 = sgn * v1, su = sgn * s; // su = u0 + u1
        const double x = a * dd + hs;
        double peak = x > 0.0 ? std::sqrt(x) : 0.0;
        const double u_hi = u0 > u1 ? u0 : u1;
        peak = peak > u_hi ? peak : u_hi; // guards rounding at the branch boundary
        const double q_hs = u * q_u, q_su = sgn * q_u, q_dd = sgn * q_dist;
        if (peak <= v) {
            const double t = (2.0 * peak - su) * inv_a;
            if (kSlope)
                *slope = q_brake + ((a * (dd + q_dd) + q_hs) / peak - q_su) * inv_a - t;
            return brake + t;
        }
        const double inv_v = inv_share / v_full;
        double cruise = (dd - (v * v - hs) * inv_a) * inv_v;
        if (kSlope) {
            const double q_cruise =
                cruise > 0.0 ? (q_dd - (v * v + hs - q_hs) * inv_a) * inv_v - cruise : 0.0;
            *slope = q_brake + q_cruise + (su - q_su) * inv_a;
        }
        cruise = cruise > 0.0 ? cruise : 0.0;
        return brake + (cruise + (2.0 * v - su) * inv_a);
    }

    // The time-optimal shape at the share: detail::solve_shape's, in the closed form of
    // time().
    SKUBA_BB_INLINE detail::Shape shape(double share) const
    {
        const double v = v_full * share;
        const double a = a_full * share;
        if (std::abs(v1) > v)
            return detail::solve_shape(d, v0, v1, a, v); // clamps the final velocity
        const double inv_a = 1.0 / a;
        detail::Shape sh;
        sh.v1 = v1;
        double dist = d, u = v0;
        if (std::abs(v0) > v) {
            sh.brake_s = (std::abs(v0) - v) * inv_a;
            sh.brake_acc = v0 > 0.0 ? -a : a;
            u = v0 > 0.0 ? v : -v;
            dist -= (v0 + u) * 0.5 * sh.brake_s;
        }
        const double s = u + v1, rn = s * 0.5 * std::abs(v1 - u), hs = 0.5 * (u * u + v1 * v1);
        const double ramp_dist = rn * inv_a;
        const bool up = dist > ramp_dist || (!(dist < ramp_dist) && s >= 0.0);
        const double sgn = up ? 1.0 : -1.0;
        const double dd = sgn * dist, u0 = sgn * u, u1 = sgn * v1;
        const double x = a * dd + hs;
        double peak = x > 0.0 ? std::sqrt(x) : 0.0;
        const double u_hi = u0 > u1 ? u0 : u1;
        peak = peak > u_hi ? peak : u_hi;
        if (peak > v) {
            peak = v;
            const double cruise = (dd - (v * v - hs) * inv_a) / v;
            sh.cruise_s = cruise > 0.0 ? cruise : 0.0;
        }
        sh.ramp1_s = (peak - u0) * inv_a;
        sh.ramp2_s = (peak - u1) * inv_a;
        sh.ramp1_acc = sgn * a;
        sh.ramp2_acc = -sgn * a;
        sh.cruise_vel = sgn * peak;
        return sh;
    }
};

#if defined(__SSE2__) && !defined(SKUBA_TRAJ_2D_SCALAR)
// Both axes' SearchAxis::time in one pass, x in the low lane and y in the high one: the
// same formulas (with 1/a as 1/A times 1/share), the branches as lane masks. A start below
// the cap gives the no-brake terms exactly (the brake time is +0).
struct AxisPair {
    __m128d d, v0, v1, abs_v0, abs_v1, a_full, v_full, inv_a_full, inv_v_full;

    AxisPair(const SearchAxis &x, const SearchAxis &y)
        : d(_mm_set_pd(y.d, x.d)), v0(_mm_set_pd(y.v0, x.v0)), v1(_mm_set_pd(y.v1, x.v1)),
          abs_v0(_mm_andnot_pd(_mm_set1_pd(-0.0), v0)), abs_v1(_mm_andnot_pd(_mm_set1_pd(-0.0), v1)),
          a_full(_mm_set_pd(y.a_full, x.a_full)), v_full(_mm_set_pd(y.v_full, x.v_full)),
          inv_a_full(_mm_div_pd(_mm_set1_pd(1.0), a_full)), inv_v_full(_mm_div_pd(_mm_set1_pd(1.0), v_full))
    {
    }

    // (t_x, t_y) at the shares (s, c) with their reciprocals; with kSlope also
    // (dt_x/d log s, dt_y/d log c) in `slope`, as SearchAxis::time. kZeroFinal: both final
    // velocities are zero, and the terms of v1 drop out (the same values: u + 0, u^2 + 0
    // and |0 - u| are exact; no cap to exceed).
    template <bool kSlope = false, bool kZeroFinal = false>
    SKUBA_BB_INLINE __m128d times(__m128d share, __m128d inv_share, __m128d *slope = nullptr) const
    {
        const __m128d half = _mm_set1_pd(0.5), zero = _mm_setzero_pd(), sign = _mm_set1_pd(-0.0);
        const __m128d v = _mm_mul_pd(v_full, share);
        const __m128d a = _mm_mul_pd(a_full, share);
        const __m128d inv_a = _mm_mul_pd(inv_a_full, inv_share);
        const __m128d brakes = _mm_cmpgt_pd(abs_v0, v);
        const __m128d brake = _mm_and_pd(brakes, _mm_mul_pd(_mm_sub_pd(abs_v0, v), inv_a));
        const __m128d u =
            _mm_or_pd(_mm_and_pd(brakes, _mm_or_pd(v, _mm_and_pd(v0, sign))), _mm_andnot_pd(brakes, v0));
        const __m128d v0u = _mm_add_pd(v0, u);
        const __m128d dist = _mm_sub_pd(d, _mm_mul_pd(_mm_mul_pd(v0u, half), brake));
        const __m128d s = kZeroFinal ? u : _mm_add_pd(u, v1);
        const __m128d rn =
            _mm_mul_pd(_mm_mul_pd(s, half), _mm_andnot_pd(sign, kZeroFinal ? u : _mm_sub_pd(v1, u)));
        const __m128d hs = _mm_mul_pd(half, kZeroFinal ? _mm_mul_pd(u, u)
                                                       : _mm_add_pd(_mm_mul_pd(u, u), _mm_mul_pd(v1, v1)));
        const __m128d ramp_dist = _mm_mul_pd(rn, inv_a);
        const __m128d up = _mm_or_pd(_mm_cmpgt_pd(dist, ramp_dist),
                                     _mm_and_pd(_mm_cmpnlt_pd(dist, ramp_dist), _mm_cmpge_pd(s, zero)));
        const __m128d flip = _mm_andnot_pd(up, sign);
        const __m128d dd = _mm_xor_pd(dist, flip), u0 = _mm_xor_pd(u, flip);
        const __m128d u1 = kZeroFinal ? zero : _mm_xor_pd(v1, flip);
        const __m128d su = kZeroFinal ? u0 : _mm_xor_pd(s, flip);
        const __m128d x = _mm_add_pd(_mm_mul_pd(a, dd), hs);
        __m128d peak = _mm_sqrt_pd(_mm_max_pd(x, zero));
        peak = _mm_max_pd(peak, _mm_max_pd(u0, u1));
        const __m128d tri = _mm_cmple_pd(peak, v);
        const __m128d t_tri = _mm_mul_pd(_mm_sub_pd(_mm_add_pd(peak, peak), su), inv_a);
        const __m128d inv_v = _mm_mul_pd(inv_v_full, inv_share);
        const __m128d cruise_raw =
            _mm_mul_pd(_mm_sub_pd(dd, _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(v, v), hs), inv_a)), inv_v);
        const __m128d cruise = _mm_max_pd(cruise_raw, zero);
        const __m128d t_cru = _mm_add_pd(cruise, _mm_mul_pd(_mm_sub_pd(_mm_add_pd(v, v), su), inv_a));
        if (kSlope) {
            // The derivatives by log share (SearchAxis::time): zero for the brake terms of a
            // start below the cap.
            const __m128d q_brake = _mm_and_pd(brakes, _mm_mul_pd(_mm_xor_pd(abs_v0, sign), inv_a));
            const __m128d q_u = _mm_and_pd(brakes, u);
            const __m128d q_dist =
                _mm_mul_pd(_mm_set1_pd(-0.5), _mm_add_pd(_mm_mul_pd(q_u, brake), _mm_mul_pd(v0u, q_brake)));
            const __m128d q_hs = _mm_mul_pd(u, q_u), q_su = _mm_xor_pd(q_u, flip),
                          q_dd = _mm_xor_pd(q_dist, flip);
            const __m128d s_tri = _mm_sub_pd(
                _mm_mul_pd(
                    _mm_sub_pd(_mm_div_pd(_mm_add_pd(_mm_mul_pd(a, _mm_add_pd(dd, q_dd)), q_hs), peak), q_su),
                    inv_a),
                t_tri);
            const __m128d q_cruise = _mm_and_pd(
                _mm_cmpgt_pd(cruise_raw, zero),
                _mm_sub_pd(
                    _mm_mul_pd(_mm_sub_pd(q_dd, _mm_mul_pd(_mm_sub_pd(_mm_add_pd(_mm_mul_pd(v, v), hs), q_hs),
                                                           inv_a)),
                               inv_v),
                    cruise_raw));
            const __m128d s_cru = _mm_add_pd(q_cruise, _mm_mul_pd(_mm_sub_pd(su, q_su), inv_a));
            *slope = _mm_add_pd(q_brake, _mm_or_pd(_mm_and_pd(tri, s_tri), _mm_andnot_pd(tri, s_cru)));
        }
        const __m128d t = _mm_add_pd(brake, _mm_or_pd(_mm_and_pd(tri, t_tri), _mm_andnot_pd(tri, t_cru)));
        if (kZeroFinal)
            return t;
        const __m128d over = _mm_cmpgt_pd(abs_v1, v); // final velocity above the cap
        return _mm_or_pd(_mm_andnot_pd(over, t), _mm_and_pd(over, _mm_set1_pd(kInf)));
    }
};
#endif

#if defined(__SSE2__) && !defined(SKUBA_TRAJ_2D_SCALAR)
// Both axes' time-optimal profiles at the shares (sa, ca) in one pass, x in the low lane:
// SearchAxis::shape's formulas (the same operations, so the same values) and
// detail::fill_profile's, without branches (the direction, the brake and the cruise as lane
// masks; each phase written at its profile's next free slot and kept only with a positive
// duration, a phase without one written as {0, 0}, so the slots from the count on stay
// zero). For final velocities within the caps at the shares (else SearchAxis::shape clamps
// them). The profiles are default-initialised.
SKUBA_BB_INLINE void axis_profiles(const SearchAxis &px, const SearchAxis &py, double sa, double ca,
                                   Profile1D &prx, Profile1D &pry)
{
    const __m128d half = _mm_set1_pd(0.5), zero = _mm_setzero_pd(), sign = _mm_set1_pd(-0.0);
    const __m128d share = _mm_set_pd(ca, sa);
    const __m128d d = _mm_set_pd(py.d, px.d), v0 = _mm_set_pd(py.v0, px.v0), v1 = _mm_set_pd(py.v1, px.v1);
    const __m128d v = _mm_mul_pd(_mm_set_pd(py.v_full, px.v_full), share);
    const __m128d a = _mm_mul_pd(_mm_set_pd(py.a_full, px.a_full), share);
    const __m128d inv_a = _mm_div_pd(_mm_set1_pd(1.0), a);
    const __m128d abs_v0 = _mm_andnot_pd(sign, v0), v0_sign = _mm_and_pd(v0, sign);
    const __m128d brakes = _mm_cmpgt_pd(abs_v0, v);
    const __m128d brake = _mm_and_pd(brakes, _mm_mul_pd(_mm_sub_pd(abs_v0, v), inv_a));
    const __m128d brake_acc = _mm_and_pd(brakes, _mm_xor_pd(a, _mm_xor_pd(v0_sign, sign))); // v0 > 0: -a
    const __m128d u = _mm_or_pd(_mm_and_pd(brakes, _mm_or_pd(v, v0_sign)), _mm_andnot_pd(brakes, v0));
    const __m128d dist = _mm_sub_pd(d, _mm_mul_pd(_mm_mul_pd(_mm_add_pd(v0, u), half), brake));
    const __m128d s = _mm_add_pd(u, v1);
    const __m128d rn = _mm_mul_pd(_mm_mul_pd(s, half), _mm_andnot_pd(sign, _mm_sub_pd(v1, u)));
    const __m128d hs = _mm_mul_pd(half, _mm_add_pd(_mm_mul_pd(u, u), _mm_mul_pd(v1, v1)));
    const __m128d ramp_dist = _mm_mul_pd(rn, inv_a);
    const __m128d up = _mm_or_pd(_mm_cmpgt_pd(dist, ramp_dist),
                                 _mm_and_pd(_mm_cmpnlt_pd(dist, ramp_dist), _mm_cmpge_pd(s, zero)));
    const __m128d flip = _mm_andnot_pd(up, sign);
    const __m128d dd = _mm_xor_pd(dist, flip), u0 = _mm_xor_pd(u, flip), u1 = _mm_xor_pd(v1, flip);
    const __m128d x = _mm_add_pd(_mm_mul_pd(a, dd), hs);
    __m128d peak = _mm_sqrt_pd(_mm_max_pd(x, zero));
    peak = _mm_max_pd(peak, _mm_max_pd(u0, u1));
    const __m128d cruises = _mm_cmpgt_pd(peak, v);
    peak = _mm_or_pd(_mm_andnot_pd(cruises, peak), _mm_and_pd(cruises, v));
    const __m128d cruise = _mm_and_pd(
        cruises,
        _mm_max_pd(_mm_div_pd(_mm_sub_pd(dd, _mm_mul_pd(_mm_sub_pd(_mm_mul_pd(v, v), hs), inv_a)), v), zero));
    const __m128d ramp1 = _mm_mul_pd(_mm_sub_pd(peak, u0), inv_a);
    const __m128d ramp2 = _mm_mul_pd(_mm_sub_pd(peak, u1), inv_a);
    const __m128d ramp1_acc = _mm_xor_pd(a, flip), ramp2_acc = _mm_xor_pd(a, _mm_xor_pd(flip, sign));
    const __m128d cruise_vel = _mm_xor_pd(peak, flip);
    const __m128d total = _mm_add_pd(brake, _mm_add_pd(cruise, _mm_add_pd(ramp1, ramp2)));
    // Direction of travel changes somewhere (fill_profile's test).
    const __m128d eps = _mm_mul_pd(_mm_set1_pd(1e-12), _mm_add_pd(_mm_set1_pd(1.0), v));
    const __m128d vmin = _mm_min_pd(_mm_min_pd(v0, cruise_vel), v1);
    const __m128d vmax = _mm_max_pd(_mm_max_pd(v0, cruise_vel), v1);
    const int reverses =
        _mm_movemask_pd(_mm_and_pd(_mm_cmplt_pd(vmin, _mm_xor_pd(eps, sign)), _mm_cmpgt_pd(vmax, eps)));
    std::size_t nx = 0, ny = 0;
    auto add = [&](__m128d duration, __m128d acc) SKUBA_BB_LAMBDA_INLINE {
        const __m128d keep = _mm_cmpgt_pd(duration, zero);
        const __m128d kd = _mm_and_pd(keep, duration), ka = _mm_and_pd(keep, acc);
        const int k = _mm_movemask_pd(keep);
        _mm_storeu_pd(&prx.phases[nx].duration_s, _mm_unpacklo_pd(kd, ka));
        _mm_storeu_pd(&pry.phases[ny].duration_s, _mm_unpackhi_pd(kd, ka));
        nx += static_cast<std::size_t>(k & 1);
        ny += static_cast<std::size_t>(k >> 1);
    };
    add(brake, brake_acc);
    add(ramp1, ramp1_acc);
    add(cruise, zero);
    add(ramp2, ramp2_acc);
    const int braked = _mm_movemask_pd(_mm_cmpgt_pd(brake, zero));
    prx.start_vel_m_s = px.v0;
    pry.start_vel_m_s = py.v0;
    prx.final_vel_m_s = px.v1;
    pry.final_vel_m_s = py.v1;
    prx.phase_count = nx;
    pry.phase_count = ny;
    _mm_storel_pd(&prx.total_time_s, total);
    _mm_storeh_pd(&pry.total_time_s, total);
    prx.braked_to_cap = (braked & 1) != 0;
    pry.braked_to_cap = (braked & 2) != 0;
    prx.reverses = (reverses & 1) != 0;
    pry.reverses = (reverses & 2) != 0;
}
#endif

// exp(u) for the search variable. Only its smoothness and monotonicity matter (the split
// it gives is checked on the axes' times), so for |u| <= 8, where the search spends its
// steps, it is (degree-7 Taylor polynomial of u/32)^32, five squarings: relative error
// below 2e-8, no library call. The polynomial in Estrin's order (pairs of terms, then
// powers x^2 and x^4): it lies on the chain of dependent operations of every search step,
// and that takes four multiply-add levels where Horner's takes seven.
SKUBA_BB_INLINE double exp_search(double u)
{
    if (!(std::abs(u) <= 8.0))
        return std::exp(u);
    const double x = u * (1.0 / 32.0);
    const double x2 = x * x, x4 = x2 * x2;
    double e = ((1.0 + x) + x2 * (0.5 + x * (1.0 / 6.0))) +
               x4 * ((1.0 / 24.0 + x * (1.0 / 120.0)) + x2 * (1.0 / 720.0 + x * (1.0 / 5040.0)));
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

#if defined(__SSE2__) && !defined(SKUBA_TRAJ_2D_SCALAR)
// log_search of both lanes in one pass (the same operations, so the same values); a lane
// outside the positive normal range takes log_search's own path.
SKUBA_BB_INLINE __m128d log_search_pair(__m128d x)
{
    const __m128d in_range = _mm_and_pd(_mm_cmpge_pd(x, _mm_set1_pd(std::numeric_limits<double>::min())),
                                        _mm_cmple_pd(x, _mm_set1_pd(std::numeric_limits<double>::max())));
    if (_mm_movemask_pd(in_range) != 3)
        return _mm_set_pd(log_search(_mm_cvtsd_f64(_mm_unpackhi_pd(x, x))), log_search(_mm_cvtsd_f64(x)));
    const __m128i b = _mm_castpd_si128(x);
    // The biased exponents from the high halves, as two 32-bit integers, then doubles.
    const __m128i high = _mm_shuffle_epi32(b, _MM_SHUFFLE(3, 1, 3, 1));
    const __m128i biased = _mm_and_si128(_mm_srli_epi32(high, 20), _mm_set1_epi32(0x7ff));
    __m128d e = _mm_cvtepi32_pd(_mm_sub_epi32(biased, _mm_set1_epi32(1023)));
    __m128d m = _mm_castsi128_pd(
        _mm_or_si128(_mm_and_si128(b, _mm_set1_epi64x(static_cast<long long>((std::uint64_t{1} << 52) - 1))),
                     _mm_set1_epi64x(static_cast<long long>(std::uint64_t{1023} << 52))));
    const __m128d one = _mm_set1_pd(1.0);
    const __m128d big = _mm_cmpgt_pd(m, _mm_set1_pd(1.4142135623730951));
    m = _mm_or_pd(_mm_andnot_pd(big, m), _mm_and_pd(big, _mm_mul_pd(m, _mm_set1_pd(0.5))));
    e = _mm_add_pd(e, _mm_and_pd(big, one));
    const __m128d z = _mm_div_pd(_mm_sub_pd(m, one), _mm_add_pd(m, one)), z2 = _mm_mul_pd(z, z);
    auto term = [&](double c, __m128d rest) { return _mm_add_pd(_mm_set1_pd(c), _mm_mul_pd(z2, rest)); };
    const __m128d poly = term(
        1.0, term(1.0 / 3.0, term(1.0 / 5.0, term(1.0 / 7.0, term(1.0 / 9.0, _mm_set1_pd(1.0 / 11.0))))));
    const __m128d l = _mm_mul_pd(_mm_mul_pd(_mm_set1_pd(2.0), z), poly);
    return _mm_add_pd(_mm_mul_pd(e, _mm_set1_pd(0.69314718055994531)), l);
}
#endif

struct Eval {
    double u, g, s, c, tx, ty;
    double gp = 0.0;     // dg/du (the search's Newton slope; 0 when not computed)
    double newton = 0.0; // g / g' in one division (with the slope; see eval)
};

// The edges of an axis' gap in its arrival times where it cannot get far enough
// (detail::gap_too_short, the same formulas) continued past where the gap vanishes: the
// edges lie 2r/A either side of a centre, r = sqrt(x), x = A d + (u0^2 + v1^2)/2, and for
// x < 0 (no gap) r = -sqrt(-x) crosses them by as much; crossed edges from the cruise term
// come as they are. So inside_gap below is continuous in the split and more negative the
// farther the gap is from opening.
SKUBA_BB_INLINE detail::Gap gap_edges(double d, double u0, double v1, double a, double v_max, double t0)
{
    const double x = a * d + 0.5 * (u0 * u0 + v1 * v1);
    const double r = x >= 0.0 ? std::sqrt(x) : -std::sqrt(-x);
    detail::Gap g;
    g.lo = std::max((-2.0 * r - u0 - v1) / a, t0);
    g.hi = r <= v_max ? (2.0 * r - u0 - v1) / a
                      : (2.0 * v_max - u0 - v1) / a +
                            (d - (2.0 * v_max * v_max - u0 * u0 - v1 * v1) / (2.0 * a)) / v_max;
    return g;
}

// An axis' two gaps (detail::arrival_times: the durations too short to get far enough and
// those too long to stay short enough) at the limits (a, v) by gap_edges, in the time
// after the brake preamble.
struct RawGaps {
    detail::Gap too_short, too_long;
    double brake_s;
};

SKUBA_BB_INLINE RawGaps raw_gaps(const SearchAxis &ax, double a, double v)
{
    const detail::Reduced r = detail::reduce(ax.d, ax.v0, ax.v1, a, v);
    const double t0 = std::abs(r.v1 - r.v) / a;
    return RawGaps{gap_edges(r.d, r.v, r.v1, a, v, t0), gap_edges(-r.d, -r.v, -r.v1, a, v, t0), r.brake_s};
}

// > 0 exactly when t lies inside the gap (edges in order); <= 0 otherwise (also for
// crossed edges: an empty gap).
SKUBA_BB_INLINE double inside_gap(const detail::Gap &g, double t) { return std::min(t - g.lo, g.hi - t); }

// The earliest duration both axes can reach their end states in, at the split (s, c).
double earliest_common(const SearchAxis &px, const SearchAxis &py, const Limits2D &lim, double s, double c,
                       double tx, double ty)
{
    if (!std::isfinite(tx) || !std::isfinite(ty))
        return kInf;
    // The slower axis' set begins at its minimum time t: when the faster axis can arrive
    // then, that is the answer without the slower axis' set.
    double t = std::max(tx, ty);
    const bool x_slower = tx >= ty;
    const detail::Arrival f_fast =
        x_slower ? detail::arrival_times(py.d, py.v0, py.v1, lim.max_acc_y_m_s2 * c, lim.max_vel_y_m_s * c)
                 : detail::arrival_times(px.d, px.v0, px.v1, lim.max_acc_x_m_s2 * s, lim.max_vel_x_m_s * s);
    if (f_fast.contains(t))
        return t;
    const detail::Arrival f_slow =
        x_slower ? detail::arrival_times(px.d, px.v0, px.v1, lim.max_acc_x_m_s2 * s, lim.max_vel_x_m_s * s)
                 : detail::arrival_times(py.d, py.v0, py.v1, lim.max_acc_y_m_s2 * c, lim.max_vel_y_m_s * c);
    const detail::Arrival &fx = x_slower ? f_slow : f_fast, &fy = x_slower ? f_fast : f_slow;
    for (int k = 0; k < 6; ++k) { // each set has at most two pieces: a few rounds settle it
        const double t1 = fy.earliest_from(fx.earliest_from(t));
        if (t1 == t)
            break;
        t = t1;
    }
    return t;
}

// The search points (u) where an axis' minimum time can jump with a nonzero final velocity:
// its direction test (detail::direction) compares the distance with the direct ramp's, and
// that flips where d A k = (v0 + v1) |v1 - v0| / 2 (the axis' share k of its limits, a start
// below the cap) or d A k = sign(v0) (v0^2 - v1^2) / 2 (a start above it: the brake's terms
// and the ramp's combine, the cap cancels). With v1 = 0 both directions take the same time
// there. Formed on first use, out of line (the search's loop keeps its values in registers).
struct JumpSplits {
    double u[4];
    int n = -1; // -1: not formed yet

    [[gnu::noinline]] void form(const SearchAxis &px, const SearchAxis &py, double ax, double ay, double vx,
                                double vy, double w0)
    {
        n = 0;
        add(px, ax, vx, [&](double k) { return k / (w0 * std::sqrt(1.0 - k * k)); });
        add(py, ay, vy, [&](double k) { return std::sqrt(1.0 - k * k) / (k * w0); });
    }

    template <class WOfShare> void add(const SearchAxis &a, double acc, double vel, WOfShare w_of_share)
    {
        if (a.v1 == 0.0)
            return;
        const double inv = 1.0 / (2.0 * acc * a.d);
        const double shares[2] = {(a.v0 + a.v1) * std::abs(a.v1 - a.v0) * inv,
                                  (a.v0 > 0.0 ? 1.0 : -1.0) * (a.v0 * a.v0 - a.v1 * a.v1) * inv};
        for (int k = 0; k < 2; ++k) {
            const double sh = shares[k];
            const bool brakes = std::abs(a.v0) > vel * sh;
            if (sh > 0.0 && sh < 1.0 && brakes == (k == 1) && std::abs(a.v1) <= vel * sh)
                u[n++] = log_search(w_of_share(sh));
        }
    }

    // A split strictly inside (lo, hi), or NaN.
    double inside(double lo, double hi) const
    {
        for (int k = 0; k < n; ++k)
            if (u[k] > lo && u[k] < hi)
                return u[k];
        return std::numeric_limits<double>::quiet_NaN();
    }
};

// Finds the split s = sin(alpha), c = cos(alpha) with t_x = t_y. t_x is non-increasing and
// t_y non-decreasing in alpha when the start is within the split caps (larger limits never
// make an axis slower). The search variable is u = log tan(alpha) (relative to the first
// guess) and the function g(u) = 2 (t_x - t_y)/(t_x + t_y) = 2 tanh(log(t_x/t_y)/2): an
// axis limited by its acceleration from rest has log t = const - 1/2 log(share), one
// limited by its cruise const - log(share), so log(t_x/t_y) is nearly linear in u and g
// is that to third order near the root, bounded far from it. The first step is Newton with
// both axes' slopes in closed form from the rest-to-rest first guess, the next ones a
// safeguarded secant / Illinois regula falsi. The search stays inside the splits whose caps
// admit both final velocities. When the minimum times jump (erratum 7) the bracket closes
// on the jump without |t_x - t_y| getting within the tolerance; then the faster axis is
// slowed to the earliest common arrival time (candidates below).
template <bool kZeroFinal>
SyncResult synchronise(const SearchAxis &px, const SearchAxis &py, const Limits2D &lim,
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
#if defined(__SSE2__) && !defined(SKUBA_TRAJ_2D_SCALAR)
    const AxisPair pair(px, py);
    // (e_x, e_y) in one pass with the pair's 1/A (the first step's split comes from them
    // directly, see eval, so that w0 = e_x/e_y is not on its chain of operations).
    const __m128d e_xy = _mm_add_pd(
        _mm_mul_pd(
            _mm_andnot_pd(
                _mm_set1_pd(-0.0),
                _mm_sub_pd(pair.d, _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(_mm_set1_pd(0.5), pair.v0), pair.abs_v0),
                                              pair.inv_a_full))),
            pair.inv_a_full),
        _mm_set1_pd(1e-12));
    const double ex = _mm_cvtsd_f64(e_xy), ey = _mm_cvtsd_f64(_mm_unpackhi_pd(e_xy, e_xy));
#else
    const SearchAxis &sx = px, &sy = py;
    const double ex = std::abs(px.d - 0.5 * px.v0 * std::abs(px.v0) / ax) / ax + 1e-12;
    const double ey = std::abs(py.d - 0.5 * py.v0 * std::abs(py.v0) / ay) / ay + 1e-12;
#endif
    const double w0 = ex / ey;
    // Splits whose caps admit the final velocities: s >= |v1x|/vx, c >= |v1y|/vy, with a
    // margin above the relative error of exp_search (2e-8), so that the split evaluated
    // at a bound still admits its final velocity.
    // (None with both final velocities zero.)
    double u_min = -kUBound, u_max = kUBound;
    if constexpr (!kZeroFinal) {
        const double s_min = std::abs(px.v1) / vx * (1.0 + 1e-7);
        const double c_min = std::abs(py.v1) / vy * (1.0 + 1e-7);
#if defined(__SSE2__) && !defined(SKUBA_TRAJ_2D_SCALAR)
        // Both bounds' logarithms in one pass (a lane without a bound takes log 1).
        const __m128d one = _mm_set1_pd(1.0), m = _mm_set_pd(c_min, s_min);
        const __m128d root = _mm_sqrt_pd(_mm_max_pd(_mm_set1_pd(1e-300), _mm_sub_pd(one, _mm_mul_pd(m, m))));
        const __m128d arg =
            _mm_div_pd(_mm_move_sd(root, m), _mm_mul_pd(_mm_set1_pd(w0), _mm_move_sd(m, root)));
        const __m128d bounded = _mm_cmpgt_pd(m, _mm_setzero_pd());
        const __m128d logs =
            log_search_pair(_mm_or_pd(_mm_and_pd(bounded, arg), _mm_andnot_pd(bounded, one)));
        if (s_min > 0.0)
            u_min = _mm_cvtsd_f64(logs);
        if (c_min > 0.0)
            u_max = _mm_cvtsd_f64(_mm_unpackhi_pd(logs, logs));
#else
        if (s_min > 0.0)
            u_min = log_search(s_min / (w0 * std::sqrt(std::max(1e-300, 1.0 - s_min * s_min))));
        if (c_min > 0.0)
            u_max = log_search(std::sqrt(std::max(1e-300, 1.0 - c_min * c_min)) / (c_min * w0));
#endif
        if (u_max < u_min)
            u_max = u_min; // final velocity on the ellipse: a single split
    }
    SyncResult r;
    // w = tan(alpha) = exp(u). With kSlope also g' = dg/du (0 otherwise): with k = d log t /
    // d log share per axis, d log s/du = c^2 and d log c/du = -s^2, so d log(t_x/t_y)/du =
    // k_x c^2 + k_y s^2. Only the search's guidance depends on g and g', the result is
    // checked on t_x - t_y itself.
    double w_cur = 0.0, u_cur = 0.0;
    auto eval = [&](double u, auto slope_tag) SKUBA_BB_LAMBDA_INLINE {
        constexpr bool kSlope = decltype(slope_tag)::value;
        if (u != u_cur)
            w_cur = w0 * exp_search(u);
        u_cur = u;
        // s = w/r, c = 1/r and their reciprocals r/w, r (r/1 is exact): two divisions each
        // way, independent of each other (in SSE2 one each).
        double gp = 0.0;
#if defined(__SSE2__) && !defined(SKUBA_TRAJ_2D_SCALAR)
        __m128d share, inv_share;
        if (kSlope && u == 0.0) {
            // The first guess itself: (s, c) = (e_x, e_y)/|e| and the reciprocals |e|/(e_x, e_y).
            const __m128d e2 = _mm_mul_pd(e_xy, e_xy);
            const __m128d h = _mm_sqrt_pd(_mm_add_pd(e2, _mm_shuffle_pd(e2, e2, 1)));
            share = _mm_div_pd(e_xy, h);
            inv_share = _mm_div_pd(h, e_xy);
        } else {
            const __m128d rr = _mm_set1_pd(std::sqrt(1.0 + w_cur * w_cur)), w1 = _mm_set_pd(1.0, w_cur);
            share = _mm_div_pd(w1, rr);
            inv_share = _mm_div_pd(rr, w1);
        }
        const double s = _mm_cvtsd_f64(share), c = _mm_cvtsd_f64(_mm_unpackhi_pd(share, share));
        __m128d dt;
        const __m128d t = pair.times<kSlope, kZeroFinal>(share, inv_share, &dt);
        const double tx = _mm_cvtsd_f64(t);
        const double ty = _mm_cvtsd_f64(_mm_unpackhi_pd(t, t));
        double newton = 0.0;
        if (kSlope) {
            const __m128d cs2 = _mm_set_pd(s * s, c * c);
            const __m128d k = _mm_mul_pd(_mm_div_pd(dt, t), cs2);
            gp = _mm_cvtsd_f64(_mm_add_sd(k, _mm_unpackhi_pd(k, k)));
            // The Newton step g / g' = n m / (2 (t'_x t_y c^2 + t'_y t_x s^2)), n = t_x - t_y,
            // m = t_x + t_y (g = 2 n/m, g' = (1 - z^2) (t'_x/t_x c^2 + t'_y/t_y s^2) and
            // 1 - z^2 = 4 t_x t_y / m^2): one division after the times instead of three in a row.
            const __m128d q = _mm_mul_pd(_mm_mul_pd(dt, _mm_shuffle_pd(t, t, 1)), cs2);
            newton = (tx - ty) * (tx + ty) / (2.0 * _mm_cvtsd_f64(_mm_add_sd(q, _mm_unpackhi_pd(q, q))));
        }
#else
        double newton = 0.0;
        const double r = std::sqrt(1.0 + w_cur * w_cur);
        const double s = w_cur / r, c = 1.0 / r;
        double dtx = 0.0, dty = 0.0;
        const double tx = sx.time<kSlope>(s, r / w_cur, &dtx);
        const double ty = sy.time<kSlope>(c, r, &dty);
        if (kSlope) {
            gp = dtx / tx * (c * c) + dty / ty * (s * s);
            newton = (tx - ty) * (tx + ty) / (2.0 * (dtx * ty * (c * c) + dty * tx * (s * s)));
        }
#endif
        // The search function: 2 (t_x - t_y)/(t_x + t_y) = 2 tanh(log(t_x/t_y)/2), log(t_x/t_y)
        // to third order and bounded (+-inf for an infinite time); its slope is
        // (1 - z^2) times that of the log ratio.
        const double z = (tx - ty) / (tx + ty);
        double g = 2.0 * z;
        if (!(g == g))
            g = tx > ty ? kInf : -kInf;
        if (kSlope)
            gp *= 1.0 - z * z;
        return Eval{u, g, s, c, tx, ty, gp, newton};
    };
    using WithSlope = std::true_type;
    using TimesOnly = std::false_type;
    w_cur = w0;
    u_cur = 0.0;
    double u = std::clamp(0.0, u_min, u_max);
    Eval lo{u_min, kInf, 0, 0, kInf, 0}, hi{u_max, -kInf, 0, 0, 0, kInf}; // g(lo) > 0 > g(hi)
    bool have_lo = false, have_hi = false;
    Eval cur{};
    // The previous point's u and g (the secant's other point; g NaN until there is one).
    double prev_u = 0.0, prev_g = std::numeric_limits<double>::quiet_NaN();
    int last = 0; // -1: the low end was replaced last, +1: the high end
    const int iters = std::clamp(opt.max_iterations, 1, kMaxSearch);
    [[maybe_unused]] JumpSplits jumps;
    int i = 0;
    for (; i < iters; ++i) {
        // The first point with the slope (its Newton step usually brackets the root and
        // lands near it), the others without (the secant through the last two has it).
        cur = i == 0 ? eval(u, WithSlope{}) : eval(u, TimesOnly{});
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
        // (g > 0 exactly when t_x > t_y, also for infinite times; the times are known a
        // division earlier than g.)
        if (cur.tx > cur.ty) { // x slower: it needs a larger share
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
        // Bracketed by finite values: g_lo > 0 > g_hi, each +-inf until its end is found
        // (or at an infinite time), so one difference tells.
        if (g_lo - g_hi < kInf) {
            // Secant through the last two points when it stays inside the bracket, else
            // Illinois regula falsi, else bisection.
            next = kInf;
            if (std::isfinite(prev_g) && cur.g != prev_g)
                next = cur.u - cur.g * (cur.u - prev_u) / (cur.g - prev_g);
            if (!(next > lo.u && next < hi.u))
                next = lo.u + w * g_lo / (g_lo - g_hi);
            if (!(next > lo.u && next < hi.u))
                next = lo.u + 0.5 * w;
            if constexpr (!kZeroFinal) {
                // g across the bracket rising far faster than its slope allows is a jump,
                // which the secant and regula falsi close on only slowly: when a jump split
                // lies inside, the next steps are just below and just above it (they close
                // the bracket when the jump is where g changes sign).
                if (g_lo - g_hi > kJumpSlope * w) {
                    if (jumps.n < 0)
                        jumps.form(px, py, ax, ay, vx, vy, w0);
                    const double uj = jumps.inside(lo.u, hi.u);
                    if (uj == uj) {
                        const double delta = 0.1 * opt.sync_tolerance_s / std::max(cur.tx, cur.ty);
                        if (uj - delta > lo.u)
                            next = uj - delta;
                        else if (uj + delta < hi.u)
                            next = uj + delta;
                    }
                }
            }
            lo.g = g_lo;
            hi.g = g_hi;
        } else {
            // Not bracketed yet: Newton at the first point (its slope in [-20, -0.05]), else
            // the secant through the last two points stepped 5 % further, or slope -3/4
            // (between the acceleration-limited -1/2 and the cruise-limited -1); then kept
            // inside the bounds.
            double slope = -0.75;
            if (cur.gp < -0.05 && cur.gp > -20.0) {
                next = cur.u - cur.newton; // Newton (g / g' formed in eval)
            } else {
                if (std::isfinite(prev_g) && std::isfinite(cur.g) && cur.u != prev_u) {
                    const double sl = (cur.g - prev_g) / (cur.u - prev_u);
                    if (sl < -0.05 && sl > -20.0)
                        slope = sl;
                }
                next = cur.u - 1.05 * cur.g / slope;
            }
            if (!std::isfinite(cur.g))
                next = lo.u + 0.5 * w;
            // Strictly inside the bounds (progress), but not held a fixed share of the bound
            // interval away from the last point: with the bounds at +-60 that forced the first
            // step to 0.6, past the root of most rest-to-rest cases.
            const double margin = std::min(0.01 * w, 1e-4);
            next = std::clamp(next, lo.u + margin, hi.u - margin);
        }
        prev_u = cur.u;
        prev_g = cur.g;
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
        // (With zero final velocities the arrival times have no gap: [minimum, inf).)
        if (kZeroFinal || !slow_faster_axis || !(t_end > std::max(e.tx, e.ty) + opt.sync_tolerance_s))
            continue;
        // phi(u): how far inside the fast axis' gap T_slow lies (> 0 at the bracket end), from
        // the gap's closed-form edges as they are before the emptiness test: for an empty gap
        // (edges crossed) it is <= 0 and continues the nonempty case continuously, so the
        // regula falsi below has finite values where the gap has closed.
        const SearchAxis &fast = x_slow ? py : px;
        const double fast_acc = x_slow ? ay : ax, fast_vel = x_slow ? vy : vx;
        auto fast_gaps = [&](const Eval &at) {
            const double share = x_slow ? at.c : at.s;
            return raw_gaps(fast, fast_acc * share, fast_vel * share);
        };
        const RawGaps at_end = fast_gaps(e);
        const double t_end_slow = std::max(e.tx, e.ty) - at_end.brake_s;
        const bool too_short = inside_gap(at_end.too_short, t_end_slow) > 0.0;
        if (!too_short && !(inside_gap(at_end.too_long, t_end_slow) > 0.0))
            continue; // (only by rounding: the fast axis can arrive with the slow one)
        auto phi = [&](double uu, Eval &out) {
            out = eval(uu, TimesOnly{});
            ++evals;
            const RawGaps g = fast_gaps(out);
            const double t_slow = (x_slow ? out.tx : out.ty) - g.brake_s;
            return inside_gap(too_short ? g.too_short : g.too_long, t_slow);
        };
        Eval ea = e, eb{};
        double pa = inside_gap(too_short ? at_end.too_short : at_end.too_long, t_end_slow);
        // The other end: first a point near the bracket end (the window usually opens
        // within a few hundredths of u), then the bound.
        const double bound = x_slow ? u_min : u_max;
        double pb = phi(ea.u + std::clamp(bound - ea.u, -kWindowProbe, kWindowProbe), eb);
        if (pb > 0.0) {
            ea = eb;
            pa = pb;
            pb = phi(bound, eb);
        }
        if (!(pb <= 0.0))
            continue; // the window never opens wide enough on this side
        int last_end = 0;
        // Until the bracket is that narrow, or the point outside the gap is within half the
        // tolerance of its edge (in the cases looked at, phi's slope in u was several times
        // the slow axis' time's, so the common time there is within less of the window's).
        for (int k = 0;
             k < 16 && std::abs(eb.u - ea.u) * std::max(eb.tx, eb.ty) > 0.5 * opt.sync_tolerance_s &&
             pb < -0.5 * opt.sync_tolerance_s;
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
        // And the last point inside the gap: where the slow axis' own time jumps inside
        // the window, phi changes sign there, and the fast axis' gap edge just before it can
        // be the earlier common time.
        if (ea.u != e.u)
            consider(ea.s, ea.c, ea.tx, ea.ty);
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

// The search, with the terms of the final velocities dropped where both are zero.
SKUBA_BB_INLINE SyncResult synchronise_any(const SearchAxis &px, const SearchAxis &py, const Limits2D &lim,
                                           const Trajectory2DOptions &opt, bool slow_faster_axis)
{
    if (px.v1 == 0.0 && py.v1 == 0.0)
        return synchronise<true>(px, py, lim, opt, slow_faster_axis);
    return synchronise<false>(px, py, lim, opt, slow_faster_axis);
}

// The acceleration limit A at which detail::solve_shape(d, v0, v1, A, v_max) takes exactly
// `t_s` on one branch of its closed form: direction `dir` (+1 up, -1 down) and either the
// triangle (peak below the cap) or the cruise. Only V is fixed (the rotation's search), so
// with K = |v0| - V the brake time is K/A and the distance after it d - B/A:
//   triangle: t A = K - su + 2 sqrt(D A + H)  -> a quadratic in A (the larger root),
//   cruise:   t = D/V + N/A                    -> A = N / (t - D/V),
// with D = dir d, H = hs - dir B, su = dir (u + v1), hs = (u^2 + v1^2)/2. NaN or a value
// the caller rejects when the branch has no such A; the caller checks the branch.
double acc_for_time(double d, double v0, double v1, double v_max, double t_s, double dir, bool cruise)
{
    double k = 0.0, u = v0, b = 0.0;
    if (std::abs(v0) > v_max) {
        k = std::abs(v0) - v_max;
        u = v0 > 0.0 ? v_max : -v_max;
        b = (v0 + u) * 0.5 * k;
    }
    const double hs = 0.5 * (u * u + v1 * v1), su = dir * (u + v1), dd = dir * d, bd = dir * b;
    if (cruise)
        return (k - (bd + v_max * v_max - hs) / v_max + 2.0 * v_max - su) / (t_s - dd / v_max);
    // t^2 A^2 + (2 t c0 - 4 D) A + c0^2 - 4 H = 0 with c0 = su - k.
    const double c0 = su - k, h = hs - bd;
    const double disc = dd * dd - t_s * c0 * dd + t_s * t_s * h;
    return (2.0 * dd - t_s * c0 + 2.0 * std::sqrt(disc)) / (t_s * t_s);
}

// A double in (0, inf): its bits as an unsigned integer lie in [1, bits of the largest
// finite double] (zero, negative numbers, infinities and NaNs fall outside).
SKUBA_BB_INLINE std::uint64_t limit_bits_minus_one(double x)
{
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b - 1;
}

void check_limits(const Limits2D &l)
{
#if defined(__SSE2__) && !defined(SKUBA_TRAJ_2D_SCALAR)
    // The same test two limits at a time: 0 < x <= the largest finite double (NaN fails).
    const __m128d zero = _mm_setzero_pd(), largest = _mm_set1_pd(std::numeric_limits<double>::max());
    const auto in_range = [&](double a, double b) {
        const __m128d v = _mm_set_pd(b, a);
        return _mm_and_pd(_mm_cmpgt_pd(v, zero), _mm_cmple_pd(v, largest));
    };
    const __m128d ok = _mm_and_pd(
        _mm_and_pd(in_range(l.max_acc_x_m_s2, l.max_acc_y_m_s2), in_range(l.max_vel_x_m_s, l.max_vel_y_m_s)),
        in_range(l.max_ang_acc_rad_s2, l.max_ang_vel_rad_s));
    const bool bad = _mm_movemask_pd(ok) != 3;
#else
    constexpr std::uint64_t kMaxFiniteBits = 0x7fefffffffffffffULL;
    const bool bad = (limit_bits_minus_one(l.max_acc_x_m_s2) >= kMaxFiniteBits) |
                     (limit_bits_minus_one(l.max_acc_y_m_s2) >= kMaxFiniteBits) |
                     (limit_bits_minus_one(l.max_vel_x_m_s) >= kMaxFiniteBits) |
                     (limit_bits_minus_one(l.max_vel_y_m_s) >= kMaxFiniteBits) |
                     (limit_bits_minus_one(l.max_ang_acc_rad_s2) >= kMaxFiniteBits) |
                     (limit_bits_minus_one(l.max_ang_vel_rad_s) >= kMaxFiniteBits);
#endif
    if (bad)
        throw std::invalid_argument("trajectory_2d: every limit must be > 0 and finite");
}

} // namespace

const char *to_string(SyncStatus s)
{
    switch (s) {
    case SyncStatus::Synchronised:
        return "synchronised";
    case SyncStatus::SynchronisedSlowedAxis:
        return "synchronised_slowed_axis";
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
    const double e2 = ex * ex + ey * ey;
    constexpr double kInside = 0.999;
    if (e2 > kInside * kInside) {
        v1 *= kInside / std::sqrt(e2);
        tr.final_velocity_clamped = true;
    }

    SearchAxis px(AxisProblem{d.x(), start.vel_m_s.x(), v1.x()}, lim.max_acc_x_m_s2, lim.max_vel_x_m_s);
    SearchAxis py(AxisProblem{d.y(), start.vel_m_s.y(), v1.y()}, lim.max_acc_y_m_s2, lim.max_vel_y_m_s);
    const bool slow = opt.fallback == SyncFallback::SlowFasterAxis;
    SyncResult sr = synchronise_any(px, py, lim, opt, slow);
    int total_iterations = sr.iterations;
    tr.sync = sr.x_slowed || sr.y_slowed ? SyncStatus::SynchronisedSlowedAxis : SyncStatus::Synchronised;
    if (!sr.synchronised) {
        tr.sync = SyncStatus::Unsynchronised;
        if (opt.fallback == SyncFallback::ReduceFinalVelocity) {
            for (double scale : {0.5, 0.0}) {
                const SearchAxis qx(AxisProblem{px.d, px.v0, px.v1 * scale}, lim.max_acc_x_m_s2,
                                    lim.max_vel_x_m_s);
                const SearchAxis qy(AxisProblem{py.d, py.v0, py.v1 * scale}, lim.max_acc_y_m_s2,
                                    lim.max_vel_y_m_s);
                SyncResult q = synchronise_any(qx, qy, lim, opt, false);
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
#if defined(__SSE2__) && !defined(SKUBA_TRAJ_2D_SCALAR)
    if (!sr.x_slowed && !sr.y_slowed && std::abs(px.v1) <= vxs && std::abs(py.v1) <= vys) {
        axis_profiles(px, py, sa, ca, tr.x, tr.y);
    } else
#endif
    {
        detail::fill_profile(tr.x,
                             sr.x_slowed ? detail::solve_fixed_time(px.d, px.v0, px.v1, axs, vxs, sr.t_common)
                                         : px.shape(sa),
                             px.v0, px.v1, vxs);
        detail::fill_profile(tr.y,
                             sr.y_slowed ? detail::solve_fixed_time(py.d, py.v0, py.v1, ays, vys, sr.t_common)
                                         : py.shape(ca),
                             py.v0, py.v1, vys);
    }
    tr.translation_time_s = std::max(tr.x.total_time_s, tr.y.total_time_s);

    // Rotation fitted inside the translation time, from angular velocity to angular velocity.
    double dth = goal.angle_rad - start.angle_rad;
    // wrap_angle(dth) without its library call for the differences of two wrapped angles:
    // remainder(dth, 2 pi) is dth -+ 2 pi for pi < |dth| < 3 pi, and that subtraction is
    // exact (Sterbenz: the operands are within a factor 2); dth = -pi maps to pi as there.
    if (dth > kPi && dth < 9.0)
        dth -= kTwoPi;
    else if (dth <= -kPi && dth > -9.0)
        dth += kTwoPi;
    else if (!(dth <= kPi && dth > -kPi))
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
            // The smallest factor in closed form, on the branch (direction, triangle or
            // cruise) of the full factor's profile, accepted when the profile there is on
            // that branch and fits (the factor is then exact); else the bisection.
            const double dir_full = rot.ramp1_acc > 0.0 ? 1.0 : -1.0;
            const bool cruise_full = rot.cruise_s > 0.0;
            bool exact = false;
            for (int branch = 0; branch < 4 && !exact; ++branch) {
                const bool cruise = cruise_full != ((branch & 1) != 0);
                const double dir = branch < 2 ? dir_full : -dir_full;
                const double a = acc_for_time(dth, w0, w1, wmax, T, dir, cruise) * (1.0 + 1e-12);
                if (!(a > amax * f_lo && a < amax))
                    continue;
                const detail::Shape sh = detail::solve_shape(dth, w0, w1, a, wmax);
                if (sh.total() <= T && (sh.ramp1_acc > 0.0) == (dir > 0.0) && (sh.cruise_s > 0.0) == cruise) {
                    rot = sh;
                    factor = a / amax;
                    exact = true;
                }
            }
            double f_hi = 1.0; // invariant: f_hi fits, f_lo does not
            for (int i = 0; i < opt.rot_iterations && !exact; ++i) {
                const double f = 0.5 * (f_lo + f_hi);
                const detail::Shape sh = detail::solve_shape(dth, w0, w1, amax * f, wmax);
                if (sh.total() <= T) {
                    f_hi = f;
                    rot = sh;
                } else {
                    f_lo = f;
                }
            }
            if (!exact)
                factor = f_hi;
        }
    }
    tr.rot_acc_factor = factor;
    detail::fill_profile(tr.rot, rot, w0, w1, wmax);
    tr.total_time_s = std::max(T, tr.rot.total_time_s);
    return tr;
}

double Trajectory2D::alpha_rad() const { return std::atan2(split_sin, split_cos); }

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
