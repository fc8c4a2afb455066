// The target side of the HAL over a register file in RAM: each call must touch the
// documented registers of docs/hal.md with the documented values.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

extern "C" {
#include "fpga_regs.h"
#include "hal_target.h"
}

namespace {

struct RegisterFile {
    std::array<uint32_t, 0x600 / 4> words{};
    uint32_t &at(uint32_t offset) { return words.at(offset / 4); }
    uintptr_t base() { return reinterpret_cast<uintptr_t>(words.data()); }
};

class HalTarget : public ::testing::Test {
protected:
    void SetUp() override
    {
        regs.at(FPGA_SYS_ID) = FPGA_ID_VALUE;
        ASSERT_EQ(hal_target_init(&hal, regs.base(), 5000u), HAL_TARGET_OK);
    }
    RegisterFile regs;
    skuba_hal_t hal{};
};

TEST(HalTargetInit, RejectsAnUnknownBitstream)
{
    RegisterFile regs;
    regs.at(FPGA_SYS_ID) = 0x12345678u;
    skuba_hal_t hal{};
    EXPECT_EQ(hal_target_init(&hal, regs.base(), 5000u), HAL_TARGET_BAD_ID);
}

TEST_F(HalTarget, InitSwitchesMotorsOffAndArmsTheWatchdog)
{
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        EXPECT_EQ(regs.at(FPGA_MOTOR_BLOCK(m) + FPGA_MOTOR_CTRL), 0u);
        EXPECT_EQ(regs.at(FPGA_MOTOR_BLOCK(m) + FPGA_MOTOR_DUTY), 0u);
    }
    EXPECT_EQ(regs.at(FPGA_SYS_WDT_TIMEOUT_US), 5000u);
    EXPECT_EQ(regs.at(FPGA_SYS_WDT_KICK), FPGA_WDT_KICK_KEY);
    EXPECT_EQ(regs.at(FPGA_SYS_TICK_CLOCKS), 50000u);
    EXPECT_EQ(regs.at(FPGA_SYS_DEADTIME), HAL_DEADTIME_DEFAULT_CLOCKS);
}

TEST_F(HalTarget, InitSetsTheRadioUartTo115200BaudAndTheKickerLinkTo460800Baud)
{
    EXPECT_EQ(regs.at(FPGA_UART_RADIO + FPGA_UART_DIVISOR), 260u); // 30 MHz / 260 = 115385 baud
    EXPECT_EQ(regs.at(FPGA_UART_KICKER + FPGA_UART_DIVISOR), 65u); // 30 MHz / 65 = 461538 baud
}

TEST_F(HalTarget, DroppedByteCountsAreRead16BitsWide)
{
    regs.at(FPGA_UART_RADIO + FPGA_UART_RX_DROPPED) = 0xABCD1234u;
    regs.at(FPGA_UART_KICKER + FPGA_UART_RX_DROPPED) = 7u;
    EXPECT_EQ(hal_radio_rx_dropped(&hal), 0x1234u);
    EXPECT_EQ(hal_kicker_rx_dropped(&hal), 7u);
}

TEST_F(HalTarget, MotorWriteClampsDutyToThePwmPeriodAndRejectsUnknownModes)
{
    hal_motor_write(&hal, 2, HAL_DRIVE_REVERSE, 2000u);
    EXPECT_EQ(regs.at(FPGA_MOTOR_BLOCK(2) + FPGA_MOTOR_CTRL), 2u);
    EXPECT_EQ(regs.at(FPGA_MOTOR_BLOCK(2) + FPGA_MOTOR_DUTY), HAL_PWM_PERIOD_CLOCKS);
    hal_motor_write(&hal, 2, static_cast<hal_drive_t>(3), 700u);
    EXPECT_EQ(regs.at(FPGA_MOTOR_BLOCK(2) + FPGA_MOTOR_CTRL), 0u);
    EXPECT_EQ(regs.at(FPGA_MOTOR_BLOCK(2) + FPGA_MOTOR_DUTY), 0u);
    regs.at(FPGA_MOTOR_BLOCK(4) + FPGA_MOTOR_DUTY) = 99u;
    hal_motor_write(&hal, HAL_MOTOR_COUNT, HAL_DRIVE_FORWARD, 700u); // no such motor
    EXPECT_EQ(regs.at(FPGA_MOTOR_BLOCK(4) + FPGA_MOTOR_DUTY), 99u);
}

TEST_F(HalTarget, ReadsLatchedHallEncoderAndAdcFields)
{
    const uint32_t b = FPGA_MOTOR_BLOCK(1);
    regs.at(b + FPGA_MOTOR_HALL) = FPGA_MOTOR_HALL_INVALID | 0x5u;
    regs.at(b + FPGA_MOTOR_HALL_BAD) = 0x12345u; // only 16 bits are defined
    regs.at(b + FPGA_MOTOR_HALL_EDGES) = 77u;
    regs.at(b + FPGA_MOTOR_HALL_LAST_US) = 0xFFFFFFF0u;
    regs.at(b + FPGA_MOTOR_HALL_PERIOD_US) = 1234u;
    regs.at(b + FPGA_MOTOR_ENC_COUNT) = 0xFFFFu;
    regs.at(b + FPGA_MOTOR_ENC_ERRORS) = 3u;
    regs.at(FPGA_ADC_RESULT(HAL_ADC_BATTERY)) = 0xF000u | 2960u; // upper bits are reserved
    hal_inputs_latch(&hal);
    EXPECT_EQ(regs.at(FPGA_SYS_LATCH), 1u);

    hal_hall_t h;
    hal_hall_read(&hal, 1, &h);
    EXPECT_EQ(h.hall, 5u);
    EXPECT_TRUE(h.invalid_hall);
    EXPECT_EQ(h.bad_transitions, 0x2345u);
    EXPECT_EQ(h.edges, 77u);
    EXPECT_EQ(h.last_edge_us, 0xFFFFFFF0u);
    EXPECT_EQ(h.edge_period_us, 1234u);

    hal_encoder_t e;
    hal_encoder_read(&hal, 1, &e);
    EXPECT_EQ(e.count, 0xFFFFu);
    EXPECT_EQ(e.errors, 3u);
    hal_encoder_read(&hal, HAL_MOTOR_DRIBBLER, &e); // the dribbler has no encoder
    EXPECT_EQ(e.count, 0u);

    // 2960 counts * 5 mV = 14.8 V
    EXPECT_EQ(hal_adc_read(&hal, HAL_ADC_BATTERY) * HAL_ADC_BATTERY_MV_PER_COUNT, 14800);
    EXPECT_EQ(hal_adc_read(&hal, HAL_ADC_CHANNELS), 0u);
}

TEST_F(HalTarget, TickFlagIsTakenOnceAndClearedByWritingOne)
{
    regs.at(FPGA_SYS_TICK) = 0u;
    EXPECT_FALSE(hal_tick_take(&hal));
    regs.at(FPGA_SYS_TICK) = FPGA_SYS_TICK_PENDING;
    EXPECT_TRUE(hal_tick_take(&hal));
    EXPECT_EQ(regs.at(FPGA_SYS_TICK), FPGA_SYS_TICK_PENDING); // the W1C write
}

TEST_F(HalTarget, IdentityComesFromTheSwitches)
{
    regs.at(FPGA_SYS_SWITCHES) = 0x1Bu; // yellow, id 11
    hal_identity_t id;
    hal_identity_read(&hal, &id);
    EXPECT_EQ(id.robot_id, 11u);
    EXPECT_EQ(id.team, 1u);
    EXPECT_FALSE(hal_estop_active(&hal));
    regs.at(FPGA_SYS_SWITCHES) = 0x3Bu;
    EXPECT_TRUE(hal_estop_active(&hal));
}

TEST_F(HalTarget, UartReadStopsWhenTheFifoIsEmpty)
{
    // A RAM register file cannot pop a FIFO: with RX_AVAIL stuck at 1 the read fills
    // exactly the caller's buffer and never more.
    regs.at(FPGA_UART_RADIO + FPGA_UART_STATUS) = FPGA_UART_RX_AVAIL;
    regs.at(FPGA_UART_RADIO + FPGA_UART_DATA) = 0xA5u;
    uint8_t buf[4] = {0, 0, 0, 0};
    EXPECT_EQ(hal_radio_read(&hal, buf, 3), 3u);
    EXPECT_EQ(buf[2], 0xA5u);
    EXPECT_EQ(buf[3], 0u);
    regs.at(FPGA_UART_KICKER + FPGA_UART_STATUS) = FPGA_UART_TX_FULL;
    EXPECT_EQ(hal_kicker_write(&hal, buf, 4), 0u);
    regs.at(FPGA_UART_KICKER + FPGA_UART_STATUS) = 0u;
    EXPECT_EQ(hal_kicker_write(&hal, buf, 4), 4u);
}

} // namespace
