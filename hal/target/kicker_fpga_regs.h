/*
 * Register map of the kicker board FPGA's cores, as seen from its soft core.
 * All registers are 32 bits wide and word aligned; reserved bits read as 0.
 * docs/kicker.md describes the board; this header is the single source of the offsets.
 *
 *   0x4000_0000  KSYS    identification, time, tick, watchdog
 *   0x4000_0100  KCAP    capacitor voltage ADC
 *   0x4000_0200  KOUT    charger enable, breakbeam input
 *   0x4000_0300  KPULSE  solenoid pulse timer
 *   0x4000_0400  KUART   serial link to the main board (same core as the main board's)
 */
#ifndef SKUBA_KICKER_FPGA_REGS_H
#define SKUBA_KICKER_FPGA_REGS_H

#define KFPGA_BASE 0x40000000u

/* KSYS */
#define KSYS_ID 0x000u             /* RO  0x534B4B31 ("SKK1") */
#define KSYS_TIME_US 0x004u        /* RO  free-running microsecond counter */
#define KSYS_TICK 0x008u           /* R/W1C bit0 PENDING: a 1 kHz period began */
#define KSYS_TICK_OVERRUNS 0x00Cu  /* RO  periods begun while PENDING was still set */
#define KSYS_TICK_CLOCKS 0x010u    /* RW  tick period in clocks (reset 30000) */
#define KSYS_WDT_KICK 0x014u       /* WO  write KWDT_KICK_KEY to restart the watchdog */
#define KSYS_WDT_TIMEOUT_US 0x018u /* RW timeout; 0 disables (reset 5000) */
#define KSYS_WDT_STATUS 0x01Cu     /* RO  bit0 EXPIRED (latched), bit1 RESET_BY_WDT (since power-up) */

#define KFPGA_ID_VALUE 0x534B4B31u
#define KWDT_KICK_KEY 0x5AFEu
#define KSYS_TICK_PENDING 0x1u
#define KSYS_WDT_EXPIRED 0x1u
#define KSYS_WDT_RESET_BY_WDT 0x2u

/* KCAP */
#define KCAP_RESULT 0x100u /* RO  bits 11..0 latest conversion, bits 31..16 conversion counter */
#define KCAP_RESULT_MASK 0xFFFu
#define KCAP_SEQ_SHIFT 16u

/* KOUT */
#define KOUT_CHARGER 0x200u   /* RW  bit0 CHARGE_EN (forced 0 while a pulse runs or after WDT) */
#define KOUT_BREAKBEAM 0x204u /* RO  bit0 BEAM_BLOCKED (raw, synchronised, not debounced) */
#define KOUT_CHARGE_EN 0x1u
#define KOUT_BEAM_BLOCKED 0x1u

/* KPULSE */
#define KPULSE_START                                                                                         \
    0x300u                   /* WO  bits 15..0 width in us, bit 16 coil (0 kick, 1 chip);                    \
                                    ignored while BUSY, for width 0 or above the CAP */
#define KPULSE_STATUS 0x304u /* RO  bit0 BUSY, bit1 REFUSED (last start ignored) */
#define KPULSE_CAP_US 0x308u /* RO  hardware width cap in us (10000) */
#define KPULSE_WIDTH_MASK 0xFFFFu
#define KPULSE_COIL_SHIFT 16u
#define KPULSE_BUSY 0x1u
#define KPULSE_REFUSED 0x2u

/* KUART: the main board's UART core (fpga_regs.h: FPGA_UART_*) */
#define KUART 0x400u
#define KUART_DATA 0x00u
#define KUART_STATUS 0x04u
#define KUART_DIVISOR 0x08u
#define KUART_RX_DROPPED 0x0Cu /* RO  bits 15..0 received bytes dropped (FIFO full), wrapping */
#define KUART_RX_AVAIL 0x1u
#define KUART_TX_FULL 0x2u
#define KUART_RX_OVERRUN 0x4u

#endif
