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

// Issue 10: exact ties between the direct ramp and the distance, with backward velocities.
TEST(Trajectory1D, TieWithBackwardVelocitiesIsTheDirectRampOf1S)
{
    // From -2 m/s to -1 m/s at 1 m/s^2 covers exactly -1.5 m in 1 s.
    EXPECT_DOUBLE_EQ(trajectory_1d_time(-1.5, -2.0, -1.0, 1.0, 3.0), 1.0);
    EXPECT_DOUBLE_EQ(trajectory_1d_time(1.5, 2.0, 1.0, 1.0, 3.0), 1.0);
    const Profile1D p = trajectory_1d(-1.5, -2.0, -1.0, 1.0, 3.0);
    ASSERT_EQ(p.phase_count, 1u);
    EXPECT_DOUBLE_EQ(p.phases[0].acc_m_s2, 1.0);
    EXPECT_FALSE(p.reverses);
    EXPECT_NEAR(p.state_at(1.0).pos_m, -1.5, 1e-12);
}

TEST(Trajectory1D, AlreadyThereMovingBackwardAtTheFinalVelocityTakes0S)
{
    EXPECT_EQ(trajectory_1d_time(0.0, -0.7, -0.7, 1.0, 1.0), 0.0);
    EXPECT_EQ(trajectory_1d(0.0, -0.7, -0.7, 1.0, 1.0).phase_count, 0u);
}

TEST(Trajectory1D, StartAboveCapBackwardBrakesToCapAndArrivesIn2S)
{
    // -4 m/s braked at 1 m/s^2 to the -2 m/s cap takes 2 s and covers exactly -6 m.
    EXPECT_DOUBLE_EQ(trajectory_1d_time(-6.0, -4.0, -2.0, 1.0, 2.0), 2.0);
    EXPECT_DOUBLE_EQ(trajectory_1d_time(6.0, 4.0, 2.0, 1.0, 2.0), 2.0);
    const Profile1D p = trajectory_1d(-6.0, -4.0, -2.0, 1.0, 2.0);
    ASSERT_EQ(p.phase_count, 1u);
    EXPECT_TRUE(p.braked_to_cap);
}

// Random cases, a share of them constructed on exact ties (D equal to the direct ramp
// distance, computed the way a caller would).
Case random_case_with_ties(std::mt19937_64 &rng)
{
    Case c = random_case(rng);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (u(rng) < 0.3) {
        // Dyadic values make the ramp distance exact in floating point.
        c.a = std::ldexp(1.0, static_cast<int>(u(rng) * 4) - 1);
        c.v = 4.0;
        c.v0 = std::ldexp(std::floor((u(rng) - 0.5) * 32.0), -3);
        c.v1 = std::ldexp(std::floor((u(rng) - 0.5) * 32.0), -3);
        c.d = (c.v0 + c.v1) * 0.5 * std::abs(c.v1 - c.v0) / c.a;
    }
    return c;
}

TEST(Trajectory1D, MirroredProblemTakesBitIdenticalTimeOn20000Cases)
{
    std::mt19937_64 rng(1010);
    for (int i = 0; i < 20000; ++i) {
        const Case c = random_case_with_ties(rng);
        const double t = trajectory_1d_time(c.d, c.v0, c.v1, c.a, c.v);
        const double m = trajectory_1d_time(-c.d, -c.v0, -c.v1, c.a, c.v);
        ASSERT_EQ(t, m) << "case " << i << ": D=" << c.d << " v0=" << c.v0 << " v1=" << c.v1 << " A=" << c.a
                        << " V=" << c.v;
        ASSERT_EQ(trajectory_1d(c.d, c.v0, c.v1, c.a, c.v).total_time_s, t);
    }
}

TEST(Trajectory1D, TieCasesAgreeWithBruteForceWithin1us)
{
    std::mt19937_64 rng(1011);
    int ties = 0;
    for (int i = 0; i < 3000; ++i) {
        const Case c = random_case_with_ties(rng);
        SCOPED_TRACE(::testing::Message() << "case " << i << ": D=" << c.d << " v0=" << c.v0 << " v1=" << c.v1
                                          << " A=" << c.a << " V=" << c.v);
        const Profile1D p = trajectory_1d(c.d, c.v0, c.v1, c.a, c.v);
        expect_feasible(p, c);
        const double brute = test::BruteForce1D(c.d, c.v0, c.v1, c.a, c.v).min_time();
        ASSERT_NEAR(brute, p.total_time_s, 1e-6);
        ties += c.v == 4.0;
    }
    EXPECT_GT(ties, 500);
}

// The achievable durations: the shortest is the time-optimal one; durations in the set
// give a profile that ends exactly at (D, v1) within the limits, durations in a gap are
// confirmed unreachable by the brute-force envelopes.
TEST(Trajectory1D, ArrivalTimeSetStartsAtOptimumAndEveryDurationInItIsReachedExactly)
{
    std::mt19937_64 rng(1012);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int gaps = 0;
    for (int i = 0; i < 3000; ++i) {
        const Case c = random_case(rng);
        SCOPED_TRACE(::testing::Message() << "case " << i << ": D=" << c.d << " v0=" << c.v0 << " v1=" << c.v1
                                          << " A=" << c.a << " V=" << c.v);
        const ArrivalTimes1D set = arrival_times_1d(c.d, c.v0, c.v1, c.a, c.v);
        const double t_opt = trajectory_1d_time(c.d, c.v0, c.v1, c.a, c.v);
        ASSERT_NEAR(set.first_begin_s, t_opt, 1e-9 * (1.0 + t_opt));
        ASSERT_LE(set.first_begin_s, set.first_end_s);
        ASSERT_LE(set.first_end_s, set.second_begin_s);
        const test::BruteForce1D brute(c.d, c.v0, c.v1, c.a, c.v);
        const double pre = std::abs(c.v0) > c.v ? (std::abs(c.v0) - c.v) / c.a : 0.0;
        if (std::isfinite(set.first_end_s)) {
            ++gaps;
            const double mid = 0.5 * (set.first_end_s + set.second_begin_s);
            if (set.second_begin_s - set.first_end_s > 1e-6) {
                EXPECT_FALSE(brute.feasible(mid - pre, 1e-9)) << "gap midpoint " << mid;
            }
        }
        // Durations drawn from the set.
        for (int k = 0; k < 4; ++k) {
            double t;
            if (std::isfinite(set.first_end_s) && k < 2)
                t = set.first_begin_s + u(rng) * (set.first_end_s - set.first_begin_s);
            else
                t = (std::isfinite(set.first_end_s) ? set.second_begin_s : set.first_begin_s) + 3.0 * u(rng);
            const Profile1D p = trajectory_1d_fixed_time(c.d, c.v0, c.v1, c.a, c.v, t);
            EXPECT_NEAR(p.total_time_s, t, 1e-9 * (1.0 + t));
            expect_feasible(p, c);
            EXPECT_NEAR(p.fixed_time_miss_m, 0.0, 1e-9 * (1 + std::abs(c.d)));
            EXPECT_TRUE(brute.feasible(t - pre, 1e-8 * (1 + std::abs(c.d))));
        }
    }
    EXPECT_GT(gaps, 20);
    std::printf("%d of 3000 cases have a gap in their arrival times\n", gaps);
}

TEST(Trajectory1D, FinalVelocityGapExampleHasTwoArrivalIntervals)
{
    // 1 m/s to 1.5 m/s over 0.3 m at 3 m/s^2 (the docs' example): 0.1925 s at the
    // earliest; later the robot would cover more than 0.3 m unless it backs up first.
    const ArrivalTimes1D set = arrival_times_1d(0.3, 1.0, 1.5, 3.0, 2.0);
    EXPECT_NEAR(set.first_begin_s, trajectory_1d_time(0.3, 1.0, 1.5, 3.0, 2.0), 1e-12);
    EXPECT_TRUE(std::isfinite(set.first_end_s));
    EXPECT_GT(set.second_begin_s, set.first_end_s);
    EXPECT_FALSE(set.contains(0.5 * (set.first_end_s + set.second_begin_s)));
    EXPECT_EQ(set.earliest_from(set.first_end_s + 1e-6), set.second_begin_s);
    EXPECT_THROW(trajectory_1d_fixed_time(0.3, 1.0, 1.5, 3.0, 2.0, 0.1), std::invalid_argument);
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
