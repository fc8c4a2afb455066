#include "kicker_hal_target.h"

#include "kicker_fpga_regs.h"

static inline volatile uint32_t *reg(const skuba_kicker_hal_t *hal, uint32_t offset)
{
    return (volatile uint32_t *)(hal->base + offset);
}

static inline uint32_t rd(const skuba_kicker_hal_t *hal, uint32_t offset) { return *reg(hal, offset); }

static inline void wr(skuba_kicker_hal_t *hal, uint32_t offset, uint32_t value) { *reg(hal, offset) = value; }

kicker_hal_target_status_t kicker_hal_target_init(skuba_kicker_hal_t *hal, uintptr_t base,
                                                  uint32_t uart_divisor, uint32_t watchdog_timeout_us)
{
    hal->base = base;
    if (rd(hal, KSYS_ID) != KFPGA_ID_VALUE) {
        return KICKER_HAL_TARGET_BAD_ID;
    }
    wr(hal, KOUT_CHARGER, 0u);
    wr(hal, KSYS_TICK_CLOCKS, KICKER_HAL_CLOCK_HZ / KICKER_HAL_TICK_HZ);
    wr(hal, KUART + KUART_DIVISOR, uart_divisor);
    wr(hal, KSYS_WDT_TIMEOUT_US, watchdog_timeout_us);
    wr(hal, KSYS_WDT_KICK, KWDT_KICK_KEY);
    return KICKER_HAL_TARGET_OK;
}

uint32_t kicker_hal_time_us(const skuba_kicker_hal_t *hal) { return rd(hal, KSYS_TIME_US); }

bool kicker_hal_tick_take(skuba_kicker_hal_t *hal)
{
    if ((rd(hal, KSYS_TICK) & KSYS_TICK_PENDING) == 0u) {
        return false;
    }
    wr(hal, KSYS_TICK, KSYS_TICK_PENDING);
    return true;
}

uint32_t kicker_hal_tick_overruns(const skuba_kicker_hal_t *hal) { return rd(hal, KSYS_TICK_OVERRUNS); }

void kicker_hal_watchdog_kick(skuba_kicker_hal_t *hal) { wr(hal, KSYS_WDT_KICK, KWDT_KICK_KEY); }

bool kicker_hal_watchdog_expired(const skuba_kicker_hal_t *hal)
{
    return (rd(hal, KSYS_WDT_STATUS) & KSYS_WDT_EXPIRED) != 0u;
}

bool kicker_hal_reset_by_watchdog(const skuba_kicker_hal_t *hal)
{
    return (rd(hal, KSYS_WDT_STATUS) & KSYS_WDT_RESET_BY_WDT) != 0u;
}

void kicker_hal_cap_read(const skuba_kicker_hal_t *hal, kicker_hal_cap_t *out)
{
    const uint32_t v = rd(hal, KCAP_RESULT);
    out->counts = (uint16_t)(v & KCAP_RESULT_MASK);
    out->seq = (uint16_t)(v >> KCAP_SEQ_SHIFT);
}

bool kicker_hal_breakbeam(const skuba_kicker_hal_t *hal)
{
    return (rd(hal, KOUT_BREAKBEAM) & KOUT_BEAM_BLOCKED) != 0u;
}

void kicker_hal_charger_enable(skuba_kicker_hal_t *hal, bool on)
{
    wr(hal, KOUT_CHARGER, on ? KOUT_CHARGE_EN : 0u);
}

bool kicker_hal_pulse_start(skuba_kicker_hal_t *hal, kicker_hal_coil_t coil, uint16_t width_us)
{
    if ((coil != KICKER_HAL_COIL_KICK && coil != KICKER_HAL_COIL_CHIP) || width_us == 0u ||
        width_us > KICKER_HAL_PULSE_CAP_US || kicker_hal_pulse_busy(hal) ||
        kicker_hal_watchdog_expired(hal)) {
        return false;
    }
    wr(hal, KPULSE_START, (uint32_t)width_us | ((uint32_t)coil << KPULSE_COIL_SHIFT));
    return (rd(hal, KPULSE_STATUS) & KPULSE_REFUSED) == 0u;
}

bool kicker_hal_pulse_busy(const skuba_kicker_hal_t *hal)
{
    return (rd(hal, KPULSE_STATUS) & KPULSE_BUSY) != 0u;
}

size_t kicker_hal_link_read(skuba_kicker_hal_t *hal, uint8_t *buf, size_t cap)
{
    size_t n = 0;
    while (n < cap && (rd(hal, KUART + KUART_STATUS) & KUART_RX_AVAIL) != 0u) {
        buf[n++] = (uint8_t)rd(hal, KUART + KUART_DATA);
    }
    return n;
}

uint32_t kicker_hal_link_rx_dropped(const skuba_kicker_hal_t *hal)
{
    return rd(hal, KUART + KUART_RX_DROPPED) & 0xFFFFu;
}

size_t kicker_hal_link_write(skuba_kicker_hal_t *hal, const uint8_t *buf, size_t len)
{
    size_t n = 0;
    while (n < len && (rd(hal, KUART + KUART_STATUS) & KUART_TX_FULL) == 0u) {
        wr(hal, KUART + KUART_DATA, buf[n++]);
    }
    return n;
}
