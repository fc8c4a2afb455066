#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "brute_force_1d.hpp"
#include "host_ai/control/trajectory_1d.hpp"

namespace skuba::ai {
namespace {

constexpr double kFrameS = 1.0 / 60.0;

struct Case {
    double d, v0, v1, a, v;
};

// Seeded random cases covering negative distances, start velocities pointing away, starts
// above the cap, nonzero (also opposite) final velocities, tiny and zero distances.
Case random_case(std::mt19937_64 &rng)
{
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Case c;
    c.a = 0.5 + 5.5 * u(rng);
    c.v = 0.3 + 3.7 * u(rng);
    const double kind = u(rng);
    c.d = kind < 0.25 ? (u(rng) - 0.5) * 0.1 : kind < 0.3 ? 0.0 : (u(rng) - 0.5) * 10.0;
    c.v0 = u(rng) < 0.1 ? 0.0 : (u(rng) - 0.5) * 3.0 * c.v; // |v0| up to 1.5 V
    c.v1 = u(rng) < 0.2 ? 0.0 : (u(rng) - 0.5) * 2.0 * c.v; // |v1| <= V
    return c;
}

// Integrates the phases independently and checks the limits and the end state.
void expect_feasible(const Profile1D &p, const Case &c)
{
    double x = 0.0, v = c.v0, t = 0.0;
    for (std::size_t i = 0; i < p.phase_count; ++i) {
        const Phase1D &ph = p.phases[i];
        ASSERT_GE(ph.duration_s, 0.0);
        ASSERT_LE(std::abs(ph.acc_m_s2), c.a * (1 + 1e-12));
        x += v * ph.duration_s + 0.5 * ph.acc_m_s2 * ph.duration_s * ph.duration_s;
        v += ph.acc_m_s2 * ph.duration_s;
        t += ph.duration_s;
        // Velocity is linear within a phase: the ends bound it. Only the brake-to-cap phase
        // may start above the cap.
        ASSERT_LE(std::abs(v), c.v + 1e-9) << "phase " << i;
    }
    EXPECT_NEAR(t, p.total_time_s, 1e-12);
    EXPECT_NEAR(x, c.d, 1e-9 * (1 + std::abs(c.d)));
    EXPECT_NEAR(v, c.v1, 1e-9);
}

TEST(Trajectory1D, RestToRestShortMoveTakesTwoSqrtDistanceOverAccS)
{
    const Profile1D p = trajectory_1d(1.0, 0.0, 0.0, 3.0, 2.0);
    EXPECT_NEAR(p.total_time_s, 2.0 * std::sqrt(1.0 / 3.0), 1e-12);
    ASSERT_EQ(p.phase_count, 2u);
    EXPECT_DOUBLE_EQ(p.phases[0].acc_m_s2, 3.0);
    EXPECT_DOUBLE_EQ(p.phases[1].acc_m_s2, -3.0);
}

TEST(Trajectory1D, LongMoveCruisesAtCapTotalVOverAPlusDOverVS)
{
    const Profile1D p = trajectory_1d(5.0, 0.0, 0.0, 2.0, 1.0);
    EXPECT_NEAR(p.total_time_s, 1.0 / 2.0 + 5.0 / 1.0, 1e-12);
    ASSERT_EQ(p.phase_count, 3u);
    EXPECT_DOUBLE_EQ(p.phases[1].acc_m_s2, 0.0);
    EXPECT_NEAR(p.state_at(2.0).vel_m_s, 1.0, 1e-12);
}

TEST(Trajectory1D, NegativeDistanceMirrorsPositiveWithNegatedAccelerations)
{
    const Profile1D pos = trajectory_1d(1.3, 0.4, -0.2, 2.5, 1.5);
    const Profile1D neg = trajectory_1d(-1.3, -0.4, 0.2, 2.5, 1.5);
    EXPECT_DOUBLE_EQ(pos.total_time_s, neg.total_time_s);
    ASSERT_EQ(pos.phase_count, neg.phase_count);
    for (std::size_t i = 0; i < pos.phase_count; ++i) {
        EXPECT_DOUBLE_EQ(pos.phases[i].acc_m_s2, -neg.phases[i].acc_m_s2);
    }
    EXPECT_NEAR(neg.state_at(neg.total_time_s).pos_m, -1.3, 1e-12);
}

TEST(Trajectory1D, StartVelocityPointingAwayBrakesTurnsAndTakes3p449S)
{
    // Brake from -1 m/s to 0 (1 s, ends 0.5 m behind), then 1.5 m rest to rest at 1 m/s^2.
    const Profile1D p = trajectory_1d(1.0, -1.0, 0.0, 1.0, 2.0);
    EXPECT_NEAR(p.total_time_s, 1.0 + 2.0 * std::sqrt(1.5), 1e-12);
    EXPECT_TRUE(p.reverses);
}

TEST(Trajectory1D, TooFastToStopOvershootsAndComesBackIn4p757S)
{
    // 2 m/s with 0.1 m to go at 1 m/s^2: stopping takes 2 m, so the optimum passes the goal,
    // turns round at 2 m and comes back: 2 s + 2 sqrt(1.9) s.
    const Profile1D p = trajectory_1d(0.1, 2.0, 0.0, 1.0, 3.0);
    EXPECT_NEAR(p.total_time_s, 2.0 + 2.0 * std::sqrt(1.9), 1e-12);
    EXPECT_TRUE(p.reverses);
    EXPECT_NEAR(p.state_at(2.0).pos_m, 2.0, 1e-12);
    EXPECT_NEAR(p.state_at(p.total_time_s).pos_m, 0.1, 1e-12);
}

TEST(Trajectory1D, FinalVelocityOppositeToMotionPassesGoalAndReturnsIn3p449S)
{
    // Reach +1 m moving at -1 m/s: peak sqrt(1.5) m/s, then down to -1 m/s.
    const Profile1D p = trajectory_1d(1.0, 0.0, -1.0, 1.0, 2.0);
    EXPECT_NEAR(p.total_time_s, std::sqrt(1.5) + (std::sqrt(1.5) + 1.0), 1e-12);
    EXPECT_TRUE(p.reverses);
    EXPECT_NEAR(p.state_at(p.total_time_s).vel_m_s, -1.0, 1e-12);
}

TEST(Trajectory1D, TooLittleRoomToReachFinalVelocityGoesRoundInsteadOfArrivingSlow)
{
    // From 1 m/s, reaching 2 m/s needs 0.75 m at 2 m/s^2; with 0.5 m the profile backs up.
    const Profile1D p = trajectory_1d(0.5, 1.0, 2.0, 2.0, 3.0);
    EXPECT_TRUE(p.reverses);
    EXPECT_GT(p.total_time_s, 0.5); // the direct ramp would take only 0.5 s
    EXPECT_NEAR(p.state_at(p.total_time_s).pos_m, 0.5, 1e-12);
    EXPECT_NEAR(p.state_at(p.total_time_s).vel_m_s, 2.0, 1e-12);
}

TEST(Trajectory1D, StartAboveCapBrakesAtFullDecelerationToCapFirst)
{
    const Profile1D p = trajectory_1d(5.0, 3.0, 0.0, 2.0, 2.0);
    ASSERT_GE(p.phase_count, 1u);
    EXPECT_TRUE(p.braked_to_cap);
    EXPECT_NEAR(p.phases[0].duration_s, 0.5, 1e-12);
    EXPECT_DOUBLE_EQ(p.phases[0].acc_m_s2, -2.0);
    EXPECT_NEAR(p.state_at(0.5).vel_m_s, 2.0, 1e-12);
}

TEST(Trajectory1D, FinalVelocityAboveCapIsClampedToCap)
{
    const Profile1D p = trajectory_1d(3.0, 0.0, 5.0, 2.0, 1.5);
    EXPECT_TRUE(p.final_velocity_clamped);
    EXPECT_DOUBLE_EQ(p.final_vel_m_s, 1.5);
    EXPECT_NEAR(p.state_at(p.total_time_s).vel_m_s, 1.5, 1e-12);
}

TEST(Trajectory1D, NothingToDoTakesZeroSeconds)
{
    EXPECT_EQ(trajectory_1d(0.0, 0.0, 0.0, 1.0, 1.0).total_time_s, 0.0);
    EXPECT_EQ(trajectory_1d(0.0, 0.7, 0.7, 1.0, 1.0).total_time_s, 0.0);
}

TEST(Trajectory1D, NonPositiveOrNonFiniteLimitsThrow)
{
    EXPECT_THROW(trajectory_1d(1.0, 0.0, 0.0, 0.0, 1.0), std::invalid_argument);
    EXPECT_THROW(trajectory_1d(1.0, 0.0, 0.0, 1.0, -1.0), std::invalid_argument);
    EXPECT_THROW(trajectory_1d(NAN, 0.0, 0.0, 1.0, 1.0), std::invalid_argument);
    EXPECT_EQ(trajectory_1d_time(1.0, 0.0, 0.0, 0.0, 1.0), INFINITY);
}

TEST(Trajectory1D, BruteForceSolverAgreesOnTextbookRestToRestTimeS)
{
    EXPECT_NEAR(test::BruteForce1D(1.0, 0, 0, 3.0, 2.0).min_time(), 2.0 * std::sqrt(1.0 / 3.0), 1e-9);
    EXPECT_NEAR(test::BruteForce1D(0.1, 2, 0, 1.0, 3.0).min_time(), 2.0 + 2.0 * std::sqrt(1.9), 1e-9);
}

TEST(Trajectory1D, FourThousandSeededCasesAreFeasibleAndNeverBeatenByBruteForceBy1usOrMore)
{
    std::mt19937_64 rng(20110601);
    int equal = 0;
    constexpr int kCases = 4000;
    for (int i = 0; i < kCases; ++i) {
        const Case c = random_case(rng);
        SCOPED_TRACE(::testing::Message() << "case " << i << ": D=" << c.d << " v0=" << c.v0 << " v1=" << c.v1
                                          << " A=" << c.a << " V=" << c.v);
        const Profile1D p = trajectory_1d(c.d, c.v0, c.v1, c.a, c.v);
        expect_feasible(p, c);
        EXPECT_EQ(trajectory_1d_time(c.d, c.v0, c.v1, c.a, c.v), p.total_time_s);
        const double brute = test::BruteForce1D(c.d, c.v0, c.v1, c.a, c.v).min_time();
        ASSERT_GE(brute, p.total_time_s - 1e-6);
        if (std::abs(brute - p.total_time_s) <= 1e-6)
            ++equal;
    }
    // The brute force finds the same optimum (it can only miss by reporting a longer time).
    EXPECT_GE(equal, kCases * 99 / 100);
    RecordProperty("brute_force_equal_cases", equal);
    std::printf("brute force equal in %d of %d cases\n", equal, kCases);
}

TEST(Trajectory1D, PerFrameMeanAccelerationsIntegrateToEndStateWithinADt2)
{
    std::mt19937_64 rng(7);
    for (int i = 0; i < 2000; ++i) {
        const Case c = random_case(rng);
        SCOPED_TRACE(::testing::Message() << "case " << i << ": D=" << c.d << " v0=" << c.v0 << " v1=" << c.v1
                                          << " A=" << c.a << " V=" << c.v);
        const Profile1D p = trajectory_1d(c.d, c.v0, c.v1, c.a, c.v);
        const int frames = static_cast<int>(std::ceil(p.total_time_s / kFrameS)) + 1;
        double x = 0.0, v = c.v0;
        for (int k = 0; k < frames; ++k) {
            const double a = p.mean_acceleration(k * kFrameS, kFrameS);
            ASSERT_LE(std::abs(a), c.a * (1 + 1e-9));
            x += v * kFrameS + 0.5 * a * kFrameS * kFrameS;
            v += a * kFrameS;
            ASSERT_NEAR(v, p.state_at((k + 1) * kFrameS).vel_m_s, 1e-9);
        }
        const State1D end = p.state_at(frames * kFrameS); // (D, v1) continued at v1
        EXPECT_NEAR(v, c.v1, 1e-9);
        EXPECT_NEAR(end.vel_m_s, c.v1, 1e-12);
        // Each switch inside a frame moves the position by at most 2A dt^2 / 8; <= 4 switches.
        EXPECT_NEAR(x, end.pos_m, c.a * kFrameS * kFrameS);
    }
}

TEST(Trajectory1D, NextFrameCommandIsMeanAccelerationOverFirstFrame)
{
    // 8.2 ms of +3 then -3 m/s^2 inside one 1/60 s frame: the mean is (v(dt) - v0)/dt.
    const Profile1D p = trajectory_1d(0.0002, 0.0, 0.0, 3.0, 2.0);
    EXPECT_LT(p.total_time_s, kFrameS);
    EXPECT_NEAR(p.next_frame_acceleration(kFrameS), 0.0, 1e-12);
    const Profile1D q = trajectory_1d(1.0, 0.0, 0.0, 3.0, 2.0);
    EXPECT_NEAR(q.next_frame_acceleration(kFrameS), 3.0, 1e-12);
    EXPECT_NEAR(q.next_frame_velocity(kFrameS), 3.0 * kFrameS, 1e-12);
}

} // namespace
} // namespace skuba::ai
