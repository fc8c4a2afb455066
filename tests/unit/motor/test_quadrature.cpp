// Quadrature decoder reference model and the per-tick speed.
#include <gtest/gtest.h>

extern "C" {
#include "motor/quadrature.h"
}

namespace {
const uint8_t kSeq[4] = {0, 1, 3, 2}; // forward: A leads B
}

TEST(Quadrature, CountsOnePerEdgeUpForwardAndDownBackward)
{
    quadrature_t q;
    quadrature_init(&q, 0);
    for (int k = 1; k <= 1440; ++k)
        EXPECT_EQ(quadrature_step(&q, kSeq[k % 4]), 1);
    EXPECT_EQ(q.count, 1440u);
    for (int k = 1439; k >= 0; --k)
        EXPECT_EQ(quadrature_step(&q, kSeq[k % 4]), -1);
    EXPECT_EQ(q.count, 0u);
    EXPECT_EQ(q.errors, 0u);
}

TEST(Quadrature, SingleLineGlitchesNetZeroAndRepeatedSamplesDoNotCount)
{
    quadrature_t q;
    quadrature_init(&q, 0);
    for (int k = 1; k <= 100; ++k) {
        quadrature_step(&q, kSeq[k % 4]);
        quadrature_step(&q, kSeq[k % 4]);      // repeated sample
        quadrature_step(&q, kSeq[k % 4] ^ 1u); // A glitch ...
        quadrature_step(&q, kSeq[k % 4]);      // ... and back
        quadrature_step(&q, kSeq[k % 4] ^ 2u); // B glitch ...
        quadrature_step(&q, kSeq[k % 4]);      // ... and back
    }
    EXPECT_EQ(q.count, 100u);
    EXPECT_EQ(q.errors, 0u);
}

TEST(Quadrature, DoubleStepsAreErrorsThatLeaveTheCountUnchanged)
{
    quadrature_t q;
    quadrature_init(&q, 0);
    quadrature_step(&q, 1);
    EXPECT_EQ(quadrature_step(&q, 2), 0); // 01 -> 10: both lines changed
    EXPECT_EQ(q.count, 1u);
    EXPECT_EQ(q.errors, 1u);
    for (uint8_t a = 0; a < 4; ++a) {
        quadrature_init(&q, a);
        EXPECT_EQ(quadrature_step(&q, a ^ 3u), 0);
        EXPECT_EQ(q.errors, 1u);
        EXPECT_EQ(q.count, 0u);
    }
    quadrature_init(&q, 0);
    EXPECT_EQ(quadrature_step(&q, 0xFD), 1); // only bits 0..1 are lines
}

TEST(Quadrature, CountAndErrorCountersWrapAt65536AndDeltaIsWrapSafe)
{
    quadrature_t q;
    quadrature_init(&q, 0);
    for (int k = 1; k <= 65536 + 10; ++k)
        quadrature_step(&q, kSeq[k % 4]);
    EXPECT_EQ(q.count, 10u);
    EXPECT_EQ(quadrature_delta(10, 65530), 16);
    EXPECT_EQ(quadrature_delta(65530, 10), -16);
    q.errors = 0xFFFF;
    quadrature_step(&q, q.state ^ 3u);
    EXPECT_EQ(q.errors, 0u);
}

TEST(Quadrature, OneCountPerTickAt1440CountsPerTurnIs2_618RadPerSecond)
{
    const int32_t scale = quadrature_speed_scale_q16(1440, 600);
    EXPECT_NEAR(scale / 65536.0, 2.0 * 3.14159265358979 * 600 / 1440, 1e-5);
    EXPECT_EQ(quadrature_speed_rad_s_q16(-100, scale), -100 * scale);
    EXPECT_EQ(quadrature_speed_rad_s_q16(32767, scale), INT32_MAX); // saturates
    EXPECT_EQ(quadrature_speed_scale_q16(0, 600), 0);
}
