// The kicker board's HAL, target side, over a register file in RAM: each call touches the
// registers of kicker_fpga_regs.h with the documented values.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

extern "C" {
#include "kicker_fpga_regs.h"
#include "kicker_hal_target.h"
}

namespace {

struct RegisterFile {
    std::array<uint32_t, 0x500 / 4> words{};
    uint32_t &at(uint32_t offset) { return words.at(offset / 4); }
    uintptr_t base() { return reinterpret_cast<uintptr_t>(words.data()); }
};

TEST(KickerHalTarget, InitRejectsAnUnknownBitstream)
{
    RegisterFile r;
    skuba_kicker_hal_t hal{};
    EXPECT_EQ(kicker_hal_target_init(&hal, r.base(), 65, 5000), KICKER_HAL_TARGET_BAD_ID);
}

TEST(KickerHalTarget, InitSwitchesTheChargerOffSetsTheTickTo1KilohertzAndArmsTheWatchdog)
{
    RegisterFile r;
    r.at(KSYS_ID) = KFPGA_ID_VALUE;
    r.at(KOUT_CHARGER) = 1;
    skuba_kicker_hal_t hal{};
    ASSERT_EQ(kicker_hal_target_init(&hal, r.base(), 65, 5000), KICKER_HAL_TARGET_OK);
    EXPECT_EQ(r.at(KOUT_CHARGER), 0u);
    EXPECT_EQ(r.at(KSYS_TICK_CLOCKS), 30000u);
    EXPECT_EQ(r.at(KUART + KUART_DIVISOR), 65u);
    EXPECT_EQ(r.at(KSYS_WDT_TIMEOUT_US), 5000u);
    EXPECT_EQ(r.at(KSYS_WDT_KICK), KWDT_KICK_KEY);
}

TEST(KickerHalTarget, PulseStartWritesWidthAndCoilAndRefusesAbove10Milliseconds)
{
    RegisterFile r;
    r.at(KSYS_ID) = KFPGA_ID_VALUE;
    skuba_kicker_hal_t hal{};
    ASSERT_EQ(kicker_hal_target_init(&hal, r.base(), 65, 5000), KICKER_HAL_TARGET_OK);
    EXPECT_TRUE(kicker_hal_pulse_start(&hal, KICKER_HAL_COIL_CHIP, 4000));
    EXPECT_EQ(r.at(KPULSE_START), 4000u | (1u << KPULSE_COIL_SHIFT));
    r.at(KPULSE_START) = 0;
    EXPECT_FALSE(kicker_hal_pulse_start(&hal, KICKER_HAL_COIL_KICK, 10001));
    EXPECT_FALSE(kicker_hal_pulse_start(&hal, KICKER_HAL_COIL_KICK, 0));
    r.at(KPULSE_STATUS) = KPULSE_BUSY;
    EXPECT_TRUE(kicker_hal_pulse_busy(&hal));
    EXPECT_FALSE(kicker_hal_pulse_start(&hal, KICKER_HAL_COIL_KICK, 1000));
    EXPECT_EQ(r.at(KPULSE_START), 0u);
}

TEST(KickerHalTarget, CapacitorReadSplitsCountsAndConversionCounter)
{
    RegisterFile r;
    r.at(KSYS_ID) = KFPGA_ID_VALUE;
    skuba_kicker_hal_t hal{};
    ASSERT_EQ(kicker_hal_target_init(&hal, r.base(), 65, 5000), KICKER_HAL_TARGET_OK);
    r.at(KCAP_RESULT) = (1234u << KCAP_SEQ_SHIFT) | 0xABCu;
    kicker_hal_cap_t c;
    kicker_hal_cap_read(&hal, &c);
    EXPECT_EQ(c.counts, 0xABCu);
    EXPECT_EQ(c.seq, 1234u);
    r.at(KOUT_BREAKBEAM) = 1;
    EXPECT_TRUE(kicker_hal_breakbeam(&hal));
    kicker_hal_charger_enable(&hal, true);
    EXPECT_EQ(r.at(KOUT_CHARGER), KOUT_CHARGE_EN);
}

} // namespace

TEST(KickerHalTarget, LinkBytesTheUartDroppedAreRead16BitsWide)
{
    RegisterFile r;
    r.at(KSYS_ID) = KFPGA_ID_VALUE;
    skuba_kicker_hal_t hal{};
    ASSERT_EQ(kicker_hal_target_init(&hal, r.base(), 65, 5000), KICKER_HAL_TARGET_OK);
    r.at(KUART + KUART_RX_DROPPED) = 0x00050003u;
    EXPECT_EQ(kicker_hal_link_rx_dropped(&hal), 3u);
}
