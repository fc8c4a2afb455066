// Trajectory_2D against the implementation it replaced (tests/unit/host_ai/control/
// trajectory_2d_reference.cpp): the cheaper split search takes the same steps, so on
// random cases the results agree to rounding: the same synchronisation status and slowed
// axis (up to an axis slowed by a rounding error), the total, translation and axis times
// within 1e-9 s, the split and the rotation's acceleration factor within 1e-9.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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
    int cases = 0, identical = 0;
    double worst_total_s = 0.0, worst_translation_s = 0.0, worst_split = 0.0;
};

void expect_agrees(const Case2D &c, const Trajectory2DOptions &opt, Agreement &a)
{
    const Trajectory2D n = trajectory_2d(c.start, c.goal, c.lim, opt);
    const Trajectory2D r = reference::trajectory_2d_reference(c.start, c.goal, c.lim, opt);
    ++a.cases;
    // An axis counts as slowed when the common time exceeds its minimum time, also by a
    // rounding error; then it runs the fixed-duration profile of (nearly) its minimum time.
    // The flag may differ only for such an axis.
    if (n.x_slowed != r.x_slowed) {
        EXPECT_NEAR(r.x.total_time_s, r.translation_time_s, 1e-9) << "x slowed differs";
    }
    if (n.y_slowed != r.y_slowed) {
        EXPECT_NEAR(r.y.total_time_s, r.translation_time_s, 1e-9) << "y slowed differs";
    }
    if (n.sync != r.sync && n.sync != SyncStatus::Unsynchronised && r.sync != SyncStatus::Unsynchronised) {
        // Synchronised against SynchronisedSlowedAxis: only through such a flag.
        EXPECT_NE(n.x_slowed || n.y_slowed, r.x_slowed || r.y_slowed);
    } else {
        EXPECT_EQ(n.sync, r.sync) << to_string(n.sync) << " vs " << to_string(r.sync);
    }
    EXPECT_EQ(n.final_vel_scale, r.final_vel_scale);
    EXPECT_EQ(n.final_velocity_clamped, r.final_velocity_clamped);
    EXPECT_EQ(n.rotation_fits, r.rotation_fits);
    EXPECT_NEAR(n.total_time_s, r.total_time_s, 1e-9);
    EXPECT_NEAR(n.translation_time_s, r.translation_time_s, 1e-9);
    EXPECT_NEAR(n.x.total_time_s, r.x.total_time_s, 1e-9);
    EXPECT_NEAR(n.y.total_time_s, r.y.total_time_s, 1e-9);
    EXPECT_NEAR(n.split_sin, r.split_sin, 1e-9);
    EXPECT_NEAR(n.split_cos, r.split_cos, 1e-9);
    EXPECT_NEAR(n.rot_acc_factor, r.rot_acc_factor, 1e-9);
    a.worst_total_s = std::max(a.worst_total_s, std::abs(n.total_time_s - r.total_time_s));
    a.worst_translation_s =
        std::max(a.worst_translation_s, std::abs(n.translation_time_s - r.translation_time_s));
    a.worst_split = std::max(a.worst_split, std::abs(n.split_sin - r.split_sin));
    a.identical += n.total_time_s == r.total_time_s && n.split_sin == r.split_sin;
}

void report(const char *what, const Agreement &a)
{
    std::printf("%s: %d cases, %d bit-identical; worst differences: total %.3g s, translation %.3g s, "
                "split %.3g\n",
                what, a.cases, a.identical, a.worst_total_s, a.worst_translation_s, a.worst_split);
}

TEST(SKUBA_REFERENCE_SUITE, ZeroFinalVelocityAgreesWithThePreviousSearchWithin1nsOnRandomCases)
{
    std::mt19937_64 rng(20261217);
    Agreement a;
    for (int i = 0; i < 20000; ++i) {
        SCOPED_TRACE(::testing::Message() << "case " << i);
        expect_agrees(random_case(rng, false), {}, a);
        if (HasFailure())
            break;
    }
    report("zero final velocity", a);
}

TEST(SKUBA_REFERENCE_SUITE, NonzeroFinalVelocityAgreesWithThePreviousSearchWithin1nsOnRandomCases)
{
    std::mt19937_64 rng(20261218);
    Agreement a;
    for (int i = 0; i < 20000; ++i) {
        SCOPED_TRACE(::testing::Message() << "case " << i);
        expect_agrees(random_case(rng, true), {}, a);
        if (HasFailure())
            break;
    }
    report("nonzero final velocity", a);
}

TEST(SKUBA_REFERENCE_SUITE, OtherFallbacksAndToleranceAgreeWithThePreviousSearchWithin1ns)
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
