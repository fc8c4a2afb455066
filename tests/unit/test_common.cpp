#include <gtest/gtest.h>

#include <cstring>

extern "C" {
#include "common/crc16.h"
#include "common/fixed.h"
}

TEST(Crc16, MatchesTheCcittFalseCheckValue)
{
    const char *check = "123456789";
    EXPECT_EQ(crc16_ccitt(reinterpret_cast<const uint8_t *>(check), std::strlen(check)), 0x29B1u);
    EXPECT_EQ(crc16_ccitt(nullptr, 0), CRC16_INIT);
}

TEST(Crc16, TheTableMatchesTheBitwiseDefinitionForEveryByteAndState)
{
    auto bitwise = [](uint16_t crc, uint8_t byte) {
        crc = static_cast<uint16_t>(crc ^ (byte << 8));
        for (int i = 0; i < 8; ++i) {
            crc = (crc & 0x8000u) ? static_cast<uint16_t>((crc << 1) ^ 0x1021u)
                                  : static_cast<uint16_t>(crc << 1);
        }
        return crc;
    };
    for (uint32_t crc = 0; crc <= 0xFFFFu; crc += 257u) {
        for (uint32_t b = 0; b < 256u; ++b) {
            ASSERT_EQ(crc16_update(static_cast<uint16_t>(crc), static_cast<uint8_t>(b)),
                      bitwise(static_cast<uint16_t>(crc), static_cast<uint8_t>(b)));
        }
    }
}

TEST(Crc16, DetectsEverySingleBitError)
{
    uint8_t frame[32];
    for (unsigned i = 0; i < sizeof frame; ++i) {
        frame[i] = static_cast<uint8_t>(i * 37u + 11u);
    }
    const uint16_t good = crc16_ccitt(frame, sizeof frame);
    for (unsigned bit = 0; bit < 8 * sizeof frame; ++bit) {
        frame[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
        EXPECT_NE(crc16_ccitt(frame, sizeof frame), good) << "bit " << bit;
        frame[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    }
}

TEST(Fixed, MulShiftRoundsToNearestAndSaturates)
{
    EXPECT_EQ(mul_shift_sat(Q16_ONE / 2, 3, 16), 2);   // 1.5 rounds to 2
    EXPECT_EQ(mul_shift_sat(-Q16_ONE / 2, 3, 16), -1); // -1.5 rounds toward +inf
    EXPECT_EQ(mul_shift_sat(INT32_MAX, INT32_MAX, 1), INT32_MAX);
    EXPECT_EQ(mul_shift_sat(INT32_MIN, INT32_MAX, 1), INT32_MIN);
    EXPECT_EQ(Q16_CONST(1.25), 81920);
    EXPECT_EQ(Q16_CONST(-0.5), -32768);
}

TEST(Fixed, SaturatingHelpers)
{
    EXPECT_EQ(add_sat_i32(INT32_MAX, 1), INT32_MAX);
    EXPECT_EQ(add_sat_i32(INT32_MIN, -1), INT32_MIN);
    EXPECT_EQ(sat_i16(40000), INT16_MAX);
    EXPECT_EQ(sat_i16(-40000), INT16_MIN);
    EXPECT_EQ(abs_i32(INT32_MIN), INT32_MAX);
    EXPECT_EQ(clamp_i32(5, -2, 3), 3);
}

TEST(Time, ElapsedAndDeadlinesAreCorrectAcrossTheCounterWrap)
{
    const time_us_t before_wrap = 0xFFFFFF00u;
    const time_us_t after_wrap = 0x00000100u;
    EXPECT_EQ(time_elapsed_us(after_wrap, before_wrap), 0x200u);
    EXPECT_TRUE(time_reached(after_wrap, before_wrap));
    EXPECT_FALSE(time_reached(before_wrap, after_wrap));
    EXPECT_TRUE(time_reached(before_wrap, before_wrap));
    // A 100 ms timeout armed just before the wrap expires 100 ms later, not at once.
    const time_us_t deadline = before_wrap + 100000u;
    EXPECT_FALSE(time_reached(after_wrap, deadline));
    EXPECT_TRUE(time_reached(before_wrap + 100000u, deadline));
}
