// FIR, PI, torque-to-duty (eq. 8 / eq. 11) and the over-current limiter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

extern "C" {
#include "control/current_limit.h"
#include "control/fir.h"
#include "control/pi.h"
#include "control/torque_control.h"
}

namespace {
constexpr double kPi = 3.14159265358979323846;

fir_t speed_fir()
{
    static const int16_t taps[FIR_SPEED_TAPS] = FIR_SPEED_TAPS_Q15_INIT;
    fir_t f;
    EXPECT_TRUE(fir_init(&f, taps, FIR_SPEED_TAPS));
    return f;
}

// Steady-state gain of the FIR for a sinusoid at f_hz (sampled at 600 Hz): the output's
// amplitude by correlation with sin and cos over whole periods after the transient.
double fir_gain(double f_hz)
{
    fir_t f = speed_fir();
    const double amp = 100.0 * 65536.0;
    double s = 0, c = 0;
    int n = 0;
    for (int k = 0; k < 1200 + 600; ++k) {
        const double ph = 2 * kPi * f_hz * k / 600.0 + 0.3;
        const int32_t y = fir_step(&f, static_cast<int32_t>(std::lround(amp * std::sin(ph))));
        if (k >= 600) {
            s += y * std::sin(ph);
            c += y * std::cos(ph);
            ++n;
        }
    }
    return 2.0 * std::sqrt(s * s + c * c) / n / amp;
}
} // namespace

TEST(Fir, DcGainIsOneWithin1LsbForSpeedsFromMinus600To600RadPerSecond)
{
    for (double w : {-600.0, -1.0, 0.0, 0.01, 2.618, 100.0, 600.0}) {
        fir_t f = speed_fir();
        const int32_t x = static_cast<int32_t>(std::lround(w * 65536));
        int32_t y = 0;
        for (int k = 0; k < 10; ++k)
            y = fir_step(&f, x);
        EXPECT_LE(std::abs(y - x), 1) << w;
    }
}

TEST(Fir, Minus3dBNear78HzMinus12dBAt150HzAndAtLeast40dBAt300Hz)
{
    EXPECT_NEAR(fir_gain(10.0), std::pow(std::cos(kPi * 10 / 600), 4), 0.01);
    const double g78 = fir_gain(78.0);
    EXPECT_NEAR(20 * std::log10(g78), -3.0, 0.3);
    EXPECT_NEAR(fir_gain(150.0), 0.25, 0.01);
    EXPECT_LT(fir_gain(300.0), 0.01);
    // a one-count flicker of the encoder (2.618 rad/s alternating) is removed
    fir_t f = speed_fir();
    const int32_t c = 171573;
    int32_t y = 0;
    for (int k = 0; k < 20; ++k)
        y = fir_step(&f, 10 * c + ((k & 1) ? c : 0));
    EXPECT_NEAR(y / 65536.0, 10.5 * 2.618, 0.01);
}

TEST(Fir, GroupDelayOfTheBinomialFilterIsTwoTicks)
{
    fir_t f = speed_fir();
    // a ramp comes out delayed by exactly 2 samples
    int32_t y = 0;
    for (int k = 0; k < 10; ++k)
        y = fir_step(&f, k * 65536);
    EXPECT_EQ(y, 7 * 65536);
}

TEST(Fir, The32BitPathOfTheBinomialFilterIsBitIdenticalToThe64BitFormulaUpTo2048RadPerSecond)
{
    fir_t f = speed_fir();
    ASSERT_TRUE(f.small);
    const int16_t taps[5] = FIR_SPEED_TAPS_Q15_INIT;
    int64_t hist[5] = {0, 0, 0, 0, 0};
    uint32_t lcg = 12345;
    for (int k = 0; k < 20000; ++k) {
        lcg = lcg * 1664525u + 1013904223u;
        const int32_t x = static_cast<int32_t>(lcg % (2u * 134217727u + 1u)) - 134217727;
        for (int i = 4; i > 0; --i)
            hist[i] = hist[i - 1];
        hist[0] = x;
        int64_t acc = 1 << 14;
        for (int i = 0; i < 5; ++i)
            acc += taps[i] * hist[i];
        ASSERT_EQ(fir_step(&f, x), static_cast<int32_t>(acc >> 15)) << k;
    }
    // beyond +-2048 rad/s the input is clamped, never overflows
    int32_t top = 0;
    for (int k = 0; k < 10; ++k)
        top = fir_step(&f, INT32_MAX);
    EXPECT_EQ(top, (INT32_MAX - 8) / 16);
    // taps that are not multiples of 2^11 take the 64-bit path
    const int16_t odd[3] = {10000, 12768, 10000};
    fir_t g;
    ASSERT_TRUE(fir_init(&g, odd, 3));
    EXPECT_FALSE(g.small);
    int32_t y = 0;
    for (int k = 0; k < 5; ++k)
        y = fir_step(&g, 1000 * 65536);
    EXPECT_EQ(y, 1000 * 65536);
}

TEST(Fir, RejectsBadTapCountsAndFallsBackToPassThrough)
{
    fir_t f;
    const int16_t taps[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
    EXPECT_FALSE(fir_init(&f, taps, 9));
    EXPECT_FALSE(fir_init(&f, taps, 0));
    EXPECT_FALSE(fir_init(&f, nullptr, 3));
    const int16_t neg[2] = {-100, 50};
    EXPECT_FALSE(fir_init(&f, neg, 2));
    EXPECT_NEAR(fir_step(&f, 65536), 65534, 2);
}

TEST(Pi, ProportionalAndIntegralTermsAddUpInOutputUnits)
{
    pi_t pi;
    const pi_gains_t g = {2 * 4096, 4096 / 2}; // kp 2 per unit, ki 0.5 per unit per tick
    ASSERT_TRUE(pi_init(&pi, &g));
    EXPECT_EQ(pi_step(&pi, 10 * 65536, -1000, 1000), 20 + 5);
    EXPECT_EQ(pi_step(&pi, 10 * 65536, -1000, 1000), 20 + 10);
    EXPECT_EQ(pi_step(&pi, 0, -1000, 1000), 10);
    EXPECT_EQ(pi_step(&pi, -4 * 65536, -1000, 1000), -8 + 8);
}

TEST(Pi, IntegratorDoesNotWindUpBeyondTheOutputLimitDuringLongSaturation)
{
    pi_t pi;
    const pi_gains_t g = {4096, 4096};
    ASSERT_TRUE(pi_init(&pi, &g));
    for (int k = 0; k < 10000; ++k)
        EXPECT_EQ(pi_step(&pi, 50 * 65536, -100, 100), 100);
    // The integrator stopped where P + I just reaches the limit (50 + 50).
    EXPECT_EQ(pi.integ_q8 >> 8, 50);
    EXPECT_EQ(pi.unclamped, 100);
    // The error reverses: the output leaves saturation at once (no stored excess).
    EXPECT_LT(pi_step(&pi, -10 * 65536, -100, 100), 100);
    // Limits shrinking below the integrator pull it in.
    pi_step(&pi, 0, -20, 20);
    EXPECT_LE(pi.integ_q8 >> 8, 20);
}

TEST(Pi, NegativeGainsAreRejected)
{
    pi_t pi;
    const pi_gains_t g = {-1, 5};
    EXPECT_FALSE(pi_init(&pi, &g));
    EXPECT_EQ(pi_step(&pi, 1000 * 65536, -100, 100), 0);
}

namespace {
torque_model_t ec45()
{
    torque_model_t m;
    const motor_params_t p = {25500, 1200};
    EXPECT_TRUE(torque_model_init(&m, &p));
    return m;
}
// Torque the EC45 (eq. 8 with its data sheet values, in double) gives at a duty.
double plant_torque(double duty, double w, double vbat = 14.8)
{
    const double km = 0.0255, r = 1.2;
    return km / r * duty * vbat - km * km / r * w;
}
} // namespace

TEST(TorqueModel, MatchesTable1KmOverRAndKmOverRKn)
{
    const torque_model_t m = ec45();
    EXPECT_NEAR(m.km_over_r_unm_per_mv_q16 / 65536.0, 21.25, 0.001); // 0.02125 N*m/V
    EXPECT_NEAR(m.damping_unm_per_rad_s_q16 / 65536.0, 541.875,
                0.001); // km^2/R = 0.000541875 (Table 1: 0.0005426)
    EXPECT_NEAR(torque_stall_unm(&m, 14800), 314500, 2);
}

TEST(TorqueControl,
     ExactInversionDeliversTheCommandedTorqueWithin1PercentOfStallFromMinus500To500RadPerSecond)
{
    const torque_model_t m = ec45();
    const double stall = 0.3145;
    double worst = 0;
    for (double w = -500; w <= 500; w += 25) {
        for (double tau = -0.3; tau <= 0.3001; tau += 0.02) {
            const double duty_needed = (tau + 0.0255 * 0.0255 / 1.2 * w) / (0.02125 * 14.8);
            if (std::fabs(duty_needed) > 0.999)
                continue; // beyond what the supply can do
            const int32_t d = torque_to_duty_q15(&m, TORQUE_TO_DUTY_EXACT, static_cast<int32_t>(tau * 1e6),
                                                 static_cast<int32_t>(w * 65536), 14800);
            const double got = plant_torque(d / 32767.0, w);
            worst = std::fmax(worst, std::fabs(got - tau));
        }
    }
    std::printf("exact inversion: worst torque error %.5f N*m (%.3f %% of stall)\n", worst,
                100 * worst / stall);
    EXPECT_LT(worst, 0.01 * stall);
}

TEST(TorqueControl, Eq11MatchesAtStandstillButMissesTheTorqueAtSpeed)
{
    const torque_model_t m = ec45();
    // standstill: both forms agree
    for (double tau : {-0.2, 0.05, 0.2}) {
        const int32_t a =
            torque_to_duty_q15(&m, TORQUE_TO_DUTY_EQ11, static_cast<int32_t>(tau * 1e6), 0, 14800);
        const int32_t b =
            torque_to_duty_q15(&m, TORQUE_TO_DUTY_EXACT, static_cast<int32_t>(tau * 1e6), 0, 14800);
        EXPECT_EQ(a, b);
        EXPECT_NEAR(plant_torque(a / 32767.0, 0), tau, 0.001);
    }
    // 0.05 N*m wanted at 200 rad/s: eq. 11 yields a braking torque (erratum 3)
    const int32_t d11 = torque_to_duty_q15(&m, TORQUE_TO_DUTY_EQ11, 50000, 200 * 65536, 14800);
    const double t11 = plant_torque(d11 / 32767.0, 200);
    std::printf("eq. 11 at 200 rad/s, 0.05 N*m wanted: duty %.3f gives %.4f N*m\n", d11 / 32767.0, t11);
    EXPECT_LT(t11, 0.0);
    // guard: near and above no-load speed the denominator stays >= stall/8, the duty
    // saturates instead of dividing by ~0
    EXPECT_EQ(torque_to_duty_q15(&m, TORQUE_TO_DUTY_EQ11, 100000, 580 * 65536, 14800), 32767);
    EXPECT_EQ(torque_to_duty_q15(&m, TORQUE_TO_DUTY_EQ11, 10000, 1000 * 65536, 14800),
              static_cast<int32_t>(std::lround(10000.0 / (314500 / 8) * 32768)));
    // braking (torque against speed): the back-EMF term is not used
    EXPECT_EQ(torque_to_duty_q15(&m, TORQUE_TO_DUTY_EQ11, -50000, 300 * 65536, 14800),
              torque_to_duty_q15(&m, TORQUE_TO_DUTY_EQ11, -50000, 0, 14800));
}

TEST(TorqueControl, RatioIsSaturatedAndZeroForBadSupply)
{
    EXPECT_EQ(ratio_q15(5, 10), 16384);
    EXPECT_EQ(ratio_q15(-5, 10), -16384);
    EXPECT_EQ(ratio_q15(20, 10), 32767);
    EXPECT_EQ(ratio_q15(INT32_MIN, 10), -32767);
    EXPECT_EQ(ratio_q15(1000000, 2000000000), 16);
    EXPECT_EQ(ratio_q15(5, 0), 0);
    const torque_model_t m = ec45();
    EXPECT_EQ(torque_to_duty_q15(&m, TORQUE_TO_DUTY_EXACT, 1000, 0, 0), 0);
}

namespace {
// Stall plant: I = duty * V / R (EC16 on 14.8 V, R = 2 ohm), measured one tick later.
struct StallPlant {
    double duty = 0;
    double current_ma() const { return duty * 14.8 / 2.0 * 1000.0; }
};
} // namespace

TEST(CurrentLimit, RegulatesAStalledMotorTo2AWithin1PercentAndNeverBelowZeroDuty)
{
    current_limit_t cl;
    const current_limit_config_t cfg = {2000, 0, 163840};
    ASSERT_TRUE(current_limit_init(&cl, &cfg));
    StallPlant p;
    int32_t applied = 32767 * 8 / 10;
    p.duty = applied / 32767.0;
    for (int k = 0; k < 60; ++k) {
        const int32_t cap = current_limit_step(&cl, static_cast<int32_t>(p.current_ma()), applied, 32767);
        EXPECT_GE(cap, 0);
        applied = std::min<int32_t>(cap, 32767);
        p.duty = applied / 32767.0;
    }
    EXPECT_TRUE(cl.limiting);
    EXPECT_NEAR(p.current_ma(), 2000.0, 20.0);
}

TEST(CurrentLimit, ReleasesWhenTheCurrentFallsAndTheCapClimbsAboveTheRequest)
{
    current_limit_t cl;
    const current_limit_config_t cfg = {2000, 0, 163840};
    ASSERT_TRUE(current_limit_init(&cl, &cfg));
    EXPECT_EQ(current_limit_step(&cl, 1500, 10000, 10000), 32767);
    EXPECT_FALSE(cl.limiting);
    EXPECT_LT(current_limit_step(&cl, 3000, 10000, 10000), 10000);
    EXPECT_TRUE(cl.limiting);
    int k = 0;
    while (cl.limiting && k < 100) {
        current_limit_step(&cl, 500, cl.cap_q15, 12000);
        ++k;
    }
    EXPECT_FALSE(cl.limiting);
    EXPECT_LT(k, 10);
    EXPECT_EQ(cl.cap_q15, 32767);
}
