// Omni-wheel kinematics in fixed point: the documented convention (drive direction
// (-sin a, cos a), counter-clockwise positive), the tables against a double-precision
// pseudo-inverse, the round-trip error, and direction-preserving saturation.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

extern "C" {
#include "robot/kinematics.h"
}

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kAlphaDeg[4] = {33.0, 147.0, 225.0, 315.0};
constexpr double kD = 0.07895;
constexpr double kR = 0.0254;

q16_t q16(double x) { return static_cast<q16_t>(std::lround(x * 65536.0)); }
double real(q16_t v) { return v / 65536.0; }
double real24(q24_t v) { return v / 16777216.0; }

Eigen::Matrix<double, 4, 3> forward()
{
    Eigen::Matrix<double, 4, 3> f;
    for (int i = 0; i < 4; ++i) {
        const double a = kAlphaDeg[i] * kPi / 180.0;
        f(i, 0) = -std::sin(a) / kR;
        f(i, 1) = std::cos(a) / kR;
        f(i, 2) = kD / kR;
    }
    return f;
}

kin_body_q16_t body(double vx, double vy, double w) { return {q16(vx), q16(vy), q16(w)}; }

TEST(Kinematics, TablesMatchTheDoublePrecisionMatrixAndPseudoInverseWithinOneLsb)
{
    const auto f = forward();
    const Eigen::Matrix<double, 3, 4> p = f.completeOrthogonalDecomposition().pseudoInverse();
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 3; ++j) {
            EXPECT_NEAR(real24(kin_forward_q24[i][j]), f(i, j), 1.0 / 16777216.0) << i << "," << j;
            EXPECT_NEAR(real24(kin_inverse_q24[j][i]), p(j, i), 1.0 / 16777216.0) << j << "," << i;
        }
    }
}

TEST(Kinematics, PositiveOmegaOf1RadPerSecondGivesFourEqualPositiveWheelSpeedsOfDOverR)
{
    kin_wheels_q16_t w;
    const kin_body_q16_t b = body(0, 0, 1.0);
    kin_body_to_wheels(&b, &w);
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(real(w.rad_s_q16[i]), kD / kR, 1e-4) << "wheel " << i;
    }
}

TEST(Kinematics, ForwardAt1MetrePerSecondSpinsFrontWheelsNegativeAndRearWheelsPositive)
{
    kin_wheels_q16_t w;
    const kin_body_q16_t b = body(1.0, 0, 0);
    kin_body_to_wheels(&b, &w);
    EXPECT_NEAR(real(w.rad_s_q16[0]), -std::sin(33 * kPi / 180) / kR, 1e-4); // -21.44 rad/s
    EXPECT_NEAR(real(w.rad_s_q16[1]), -std::sin(147 * kPi / 180) / kR, 1e-4);
    EXPECT_NEAR(real(w.rad_s_q16[2]), -std::sin(225 * kPi / 180) / kR, 1e-4); // +27.84 rad/s
    EXPECT_NEAR(real(w.rad_s_q16[3]), -std::sin(315 * kPi / 180) / kR, 1e-4);
}

TEST(Kinematics, SpinningOneWheelPositiveTurnsTheRobotCounterClockwiseAndPushesAlongItsDriveDirection)
{
    for (int i = 0; i < 4; ++i) {
        kin_wheels_q16_t w{};
        w.rad_s_q16[i] = q16(10.0);
        kin_body_q16_t b;
        kin_wheels_to_body(&w, &b);
        EXPECT_GT(real(b.omega_rad_s_q16), 0.5) << "wheel " << i << " turns the robot counter-clockwise";
        const double a = kAlphaDeg[i] * kPi / 180.0;
        const double along = real(b.vx_m_s_q16) * -std::sin(a) + real(b.vy_m_s_q16) * std::cos(a);
        EXPECT_GT(along, 0.0) << "wheel " << i << " pushes along (-sin a, cos a)";
    }
}

TEST(Kinematics, BodyToWheelsToBodyRoundTripErrsBelow0_1MillimetrePerSecondAnd1MilliradPerSecond)
{
    double worst_v = 0, worst_w = 0;
    for (double vx = -4.0; vx <= 4.0; vx += 0.37) {
        for (double vy = -4.0; vy <= 4.0; vy += 0.41) {
            for (double om = -20.0; om <= 20.0; om += 3.3) {
                const kin_body_q16_t b = body(vx, vy, om);
                kin_wheels_q16_t w;
                kin_body_to_wheels(&b, &w);
                kin_body_q16_t back;
                kin_wheels_to_body(&w, &back);
                worst_v = std::max(worst_v, std::fabs(real(back.vx_m_s_q16) - real(b.vx_m_s_q16)));
                worst_v = std::max(worst_v, std::fabs(real(back.vy_m_s_q16) - real(b.vy_m_s_q16)));
                worst_w = std::max(worst_w, std::fabs(real(back.omega_rad_s_q16) - real(b.omega_rad_s_q16)));
            }
        }
    }
    EXPECT_LT(worst_v, 1e-4);
    EXPECT_LT(worst_w, 1e-3);
}

TEST(Kinematics, FixedPointWheelSpeedsMatchDoublesWithin1MilliradPerSecond)
{
    const auto f = forward();
    for (double vx = -3.0; vx <= 3.0; vx += 0.7) {
        for (double om = -10.0; om <= 10.0; om += 2.9) {
            const kin_body_q16_t b = body(vx, -0.5 * vx, om);
            kin_wheels_q16_t w;
            kin_body_to_wheels(&b, &w);
            const Eigen::Vector4d ref =
                f * Eigen::Vector3d(real(b.vx_m_s_q16), real(b.vy_m_s_q16), real(b.omega_rad_s_q16));
            for (int i = 0; i < 4; ++i) {
                EXPECT_NEAR(real(w.rad_s_q16[i]), ref(i), 1e-3);
            }
        }
    }
}

TEST(Kinematics, SaturatedWheelSpeedsAreScaledTogetherKeepingTheDirectionOfMotion)
{
    const kin_body_q16_t b = body(3.0, 2.0, 6.0); // needs ~ 180 rad/s on one wheel
    kin_wheels_q16_t free_w, lim;
    kin_body_to_wheels(&b, &free_w);
    const q16_t limit = q16(100.0);
    EXPECT_TRUE(kin_body_to_wheels_limited(&b, limit, &lim));
    double peak = 0, free_peak = 0;
    for (int i = 0; i < 4; ++i) {
        EXPECT_LE(std::abs(lim.rad_s_q16[i]), limit) << "wheel " << i;
        peak = std::max(peak, std::fabs(real(lim.rad_s_q16[i])));
        free_peak = std::max(free_peak, std::fabs(real(free_w.rad_s_q16[i])));
    }
    EXPECT_NEAR(peak, 100.0, 1e-3);
    const double scale = 100.0 / free_peak;
    for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(real(lim.rad_s_q16[i]), scale * real(free_w.rad_s_q16[i]), 1e-4)
            << "same factor, wheel " << i;
    }
    kin_body_q16_t got;
    kin_wheels_to_body(&lim, &got);
    // Same direction: the body velocity is the commanded one times the same factor.
    EXPECT_NEAR(real(got.vx_m_s_q16), scale * 3.0, 1e-3);
    EXPECT_NEAR(real(got.vy_m_s_q16), scale * 2.0, 1e-3);
    EXPECT_NEAR(real(got.omega_rad_s_q16), scale * 6.0, 1e-2);
    EXPECT_NEAR(std::atan2(real(got.vy_m_s_q16), real(got.vx_m_s_q16)), std::atan2(2.0, 3.0), 1e-3);
}

TEST(Kinematics, WheelsBelowTheLimitAreNotScaled)
{
    const kin_body_q16_t b = body(0.5, 0.0, 0.0);
    kin_wheels_q16_t a, l;
    kin_body_to_wheels(&b, &a);
    EXPECT_FALSE(kin_body_to_wheels_limited(&b, q16(100.0), &l));
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(a.rad_s_q16[i], l.rad_s_q16[i]);
    }
    EXPECT_TRUE(kin_body_to_wheels_limited(&b, 0, &l));
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(l.rad_s_q16[i], 0);
    }
}

TEST(Kinematics, ExtremeInputsSaturateInsteadOfWrapping)
{
    const kin_body_q16_t b{INT32_MAX, INT32_MIN, INT32_MAX};
    kin_wheels_q16_t w;
    kin_body_to_wheels(&b, &w);
    EXPECT_EQ(w.rad_s_q16[0], INT32_MIN); // -sin(33) * +max + cos(33) * -max + d/r * max < 0
    kin_wheels_q16_t lim;
    kin_body_to_wheels_limited(&b, q16(300.0), &lim);
    for (int i = 0; i < 4; ++i) {
        EXPECT_LE(std::abs(lim.rad_s_q16[i]), q16(300.0));
    }
}

TEST(Kinematics, RadioUnitConversionsRoundToNearest)
{
    EXPECT_EQ(kin_q16_from_milli(1000), 65536);
    EXPECT_EQ(kin_q16_from_milli(-1500), -98304);
    EXPECT_EQ(kin_milli_from_q16(65536), 1000);
    EXPECT_EQ(kin_milli_from_q16(-98304), -1500);
    EXPECT_EQ(kin_q16_from_centi(100), 65536);
    EXPECT_EQ(kin_centi_from_q16(q16(-2.345)), -235);
    for (int32_t mm = -5000; mm <= 5000; mm += 7) {
        EXPECT_EQ(kin_milli_from_q16(kin_q16_from_milli(mm)), mm);
    }
}

} // namespace
