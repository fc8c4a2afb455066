// Trajectory_2D against the implementation it replaced (tests/unit/host_ai/control/
// trajectory_2d_reference.cpp). The search now takes other steps (a Newton first step from
// the axes' slopes), so it stops at other splits within the synchronisation tolerance: the
// comparison checks the contract (see expect_agrees), not the arithmetic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "common/constants.hpp"
#include "host_ai/control/trajectory_2d.hpp"
#include "tests/unit/host_ai/control/trajectory_2d_reference.hpp"

// The library's search (with the SSE2 pass on x86-64), or the plain one in its own build
// (tests/unit/host_ai/control/CMakeLists.txt).
#if defined(SKUBA_TRAJ_2D_SCALAR)
#define SKUBA_REFERENCE_SUITE Trajectory2DReferenceScalar
#else
#define SKUBA_REFERENCE_SUITE Trajectory2DReference
#endif

namespace skuba::ai {
namespace {

struct Case2D {
    State2D start, goal;
    Limits2D lim;
};

// Random limits (forward faster than sideways), starts up to 1.2 times the caps, short and
// long moves, zero and nonzero start and final velocities.
Case2D random_case(std::mt19937_64 &rng, bool nonzero_final_vel)
{
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_real_distribution<double> p(0.0, 1.0);
    Case2D c;
    c.lim.max_acc_x_m_s2 = 1.0 + 4.0 * p(rng);
    c.lim.max_acc_y_m_s2 = c.lim.max_acc_x_m_s2 * (0.5 + 0.5 * p(rng));
    c.lim.max_vel_x_m_s = 0.8 + 2.2 * p(rng);
    c.lim.max_vel_y_m_s = c.lim.max_vel_x_m_s * (0.5 + 0.5 * p(rng));
    c.lim.max_ang_acc_rad_s2 = 5.0 + 20.0 * p(rng);
    c.lim.max_ang_vel_rad_s = 2.0 + 6.0 * p(rng);
    c.start.pos_m = {4.0 * u(rng), 3.0 * u(rng)};
    c.goal.pos_m = p(rng) < 0.2 ? c.start.pos_m + Eigen::Vector2d(0.05 * u(rng), 0.05 * u(rng))
                                : Eigen::Vector2d(4.0 * u(rng), 3.0 * u(rng));
    c.start.vel_m_s = {1.2 * c.lim.max_vel_x_m_s * u(rng), 1.2 * c.lim.max_vel_y_m_s * u(rng)};
    if (p(rng) < 0.1)
        c.start.vel_m_s.setZero();
    if (p(rng) < 0.05)
        c.goal.pos_m.x() = c.start.pos_m.x(); // one axis without a distance
    if (nonzero_final_vel)
        c.goal.vel_m_s = {0.9 * c.lim.max_vel_x_m_s * u(rng), 0.9 * c.lim.max_vel_y_m_s * u(rng)};
    c.start.angle_rad = kPi * u(rng);
    c.goal.angle_rad = kPi * u(rng);
    c.start.ang_vel_rad_s = 3.0 * u(rng);
    c.goal.ang_vel_rad_s = p(rng) < 0.5 ? 0.0 : 2.0 * u(rng);
    return c;
}

struct Agreement {
    int cases = 0, identical = 0, both_equal_times = 0, slowed = 0;
    int budget_status_differs = 0; // with fewer steps than the default: status differs
    double worst_total_s = 0.0, worst_translation_s = 0.0, worst_split = 0.0;
    double worst_equal_translation_s = 0.0; // both with equal minimum times
    double worst_later_s = 0.0;             // translation time later than the reference's
};

// The contract, not the arithmetic: the search takes other steps than the reference's
// (it stops anywhere within the synchronisation tolerance), so the results differ by up to
// about that tolerance. Checked: a reference that synchronised is not replaced by a
// fallback; the axes arrive within the tolerance (exactly together when an axis is
// slowed); with equal minimum times on both sides the translation times agree within the
// tolerance, and otherwise (an axis slowed on either side: the result depends on where the
// search's bracket closed on the jump) it is never later than the reference's by more than
// kSlowedLaterBoundS.
constexpr double kSlowedLaterBoundS = 5e-3;

bool synchronised(SyncStatus s)
{
    return s == SyncStatus::Synchronised || s == SyncStatus::SynchronisedSlowedAxis;
}

void expect_agrees(const Case2D &c, const Trajectory2DOptions &opt, Agreement &a)
{
    const Trajectory2D n = trajectory_2d(c.start, c.goal, c.lim, opt);
    const Trajectory2D r = reference::trajectory_2d_reference(c.start, c.goal, c.lim, opt);
    ++a.cases;
    // With fewer steps than the default the two searches can run out of steps on different
    // cases (either way round): the status is compared only with the default budget.
    const bool budget_limited = opt.max_iterations < Trajectory2DOptions{}.max_iterations;
    if (budget_limited) {
        a.budget_status_differs += n.sync != r.sync;
    } else if (synchronised(r.sync)) {
        EXPECT_TRUE(synchronised(n.sync)) << to_string(n.sync) << " where the reference synchronised";
    }
    if (r.sync != SyncStatus::Unsynchronised && !budget_limited) {
        EXPECT_NE(n.sync, SyncStatus::Unsynchronised)
            << "reference " << to_string(r.sync) << " after " << r.iterations << " steps, this after "
            << n.iterations << ", |t_x - t_y| " << std::abs(n.x.total_time_s - n.y.total_time_s)
            << " s, tolerance " << opt.sync_tolerance_s << " s, at most " << opt.max_iterations << " steps";
        EXPECT_GE(n.final_vel_scale, r.final_vel_scale);
    }
    // (An axis with nothing to do keeps zero time: not a mismatch.)
    const bool idle_axis = n.x.phase_count == 0 || n.y.phase_count == 0;
    if ((n.sync == SyncStatus::Synchronised || n.sync == SyncStatus::FallbackReducedFinalVelocity) &&
        !idle_axis) {
        EXPECT_LE(std::abs(n.x.total_time_s - n.y.total_time_s), opt.sync_tolerance_s + 1e-12);
    } else if (n.sync == SyncStatus::SynchronisedSlowedAxis) {
        EXPECT_NEAR(n.x.total_time_s, n.y.total_time_s, 1e-9);
        ++a.slowed;
    }
    EXPECT_EQ(n.final_velocity_clamped, r.final_velocity_clamped);
    if (n.rotation_fits) {
        EXPECT_LE(n.rot.total_time_s, n.translation_time_s + 1e-12);
    }
    EXPECT_NEAR(n.total_time_s, std::max(n.translation_time_s, n.rot.total_time_s), 1e-12);
    if (n.sync == SyncStatus::Synchronised && r.sync == SyncStatus::Synchronised) {
        ++a.both_equal_times;
        EXPECT_NEAR(n.translation_time_s, r.translation_time_s, opt.sync_tolerance_s);
        a.worst_equal_translation_s =
            std::max(a.worst_equal_translation_s, std::abs(n.translation_time_s - r.translation_time_s));
    }
    if (!budget_limited && r.sync != SyncStatus::Unsynchronised && n.sync != SyncStatus::Unsynchronised) {
        EXPECT_LE(n.translation_time_s, r.translation_time_s + kSlowedLaterBoundS);
        a.worst_later_s = std::max(a.worst_later_s, n.translation_time_s - r.translation_time_s);
    }
    a.worst_total_s = std::max(a.worst_total_s, std::abs(n.total_time_s - r.total_time_s));
    a.worst_translation_s =
        std::max(a.worst_translation_s, std::abs(n.translation_time_s - r.translation_time_s));
    a.worst_split = std::max(a.worst_split, std::abs(n.split_sin - r.split_sin));
    a.identical += n.total_time_s == r.total_time_s && n.split_sin == r.split_sin;
}

void report(const char *what, const Agreement &a)
{
    std::printf("%s: %d cases (%d with another status within a smaller step budget), %d bit-identical, %d "
                "with an axis slowed; both with equal minimum times: %d, "
                "translation times within %.3g s; worst differences: total %.3g s, translation %.3g s "
                "(at most %.3g s later), split %.3g\n",
                what, a.cases, a.budget_status_differs, a.identical, a.slowed, a.both_equal_times,
                a.worst_equal_translation_s, a.worst_total_s, a.worst_translation_s, a.worst_later_s,
                a.worst_split);
}

// 20,000 random cases with the default options, zero or nonzero final velocities.
void expect_agrees_on_random_cases(std::uint64_t seed, bool nonzero_final_vel)
{
    std::mt19937_64 rng(seed);
    Agreement a;
    for (int i = 0; i < 20000; ++i) {
        SCOPED_TRACE(::testing::Message() << "case " << i);
        expect_agrees(random_case(rng, nonzero_final_vel), {}, a);
        if (::testing::Test::HasFailure())
            break;
    }
    report(nonzero_final_vel ? "nonzero final velocity" : "zero final velocity", a);
}

TEST(SKUBA_REFERENCE_SUITE, ZeroFinalVelocityMeetsThePreviousSearchsContractWithin1msOnRandomCases)
{
    expect_agrees_on_random_cases(20261217, false);
}

TEST(SKUBA_REFERENCE_SUITE, NonzeroFinalVelocityMeetsThePreviousSearchsContractWithin1msOnRandomCases)
{
    expect_agrees_on_random_cases(20261218, true);
}

TEST(SKUBA_REFERENCE_SUITE, OtherFallbacksAndToleranceMeetThePreviousSearchsContract)
{
    std::mt19937_64 rng(20261219);
    Agreement a;
    for (int i = 0; i < 6000; ++i) {
        SCOPED_TRACE(::testing::Message() << "case " << i);
        Trajectory2DOptions opt;
        opt.fallback = i % 3 == 0   ? SyncFallback::ReduceFinalVelocity
                       : i % 3 == 1 ? SyncFallback::KeepAxesIndependent
                                    : SyncFallback::SlowFasterAxis;
        opt.sync_tolerance_s = (i / 3) % 2 == 0 ? 1e-3 : 1e-6;
        opt.max_iterations = (i / 6) % 2 == 0 ? 24 : 8;
        expect_agrees(random_case(rng, i % 4 != 0), opt, a);
        if (HasFailure())
            break;
    }
    report("other options", a);
}

} // namespace
} // namespace skuba::ai
