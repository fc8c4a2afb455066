/*
 * Register map of the main board FPGA's cores, as seen from the soft core.
 * All registers are 32 bits wide and word aligned; reserved bits read as 0.
 * docs/hal.md describes every field; this header is the single source of the offsets.
 * Every name carries the FPGA_ prefix (the firmware's own MOTOR_FAULT_* bits are another
 * thing).
 *
 * Outputs on the tick boundary: a write to a motor's CTRL or DUTY lands in its shadow
 * register; the tick timer copies every shadow register into the power stage at the
 * instant a control period begins (when it sets SYS_TICK.PENDING). What the firmware
 * computes in tick n therefore acts from the start of tick n+1, whatever the compute
 * time. Reading CTRL or DUTY returns the shadow register.
 *
 *   0x4000_0000  SYS     identification, time, control tick, watchdog, input latch
 *   0x4000_0100  MOTOR0  wheel 0 ... each motor block is 0x40 bytes
 *   0x4000_01C0  MOTOR4  dribbler
 *   0x4000_0300  ADC     latched conversion results
 *   0x4000_0400  RADIO   UART to the 2.4 GHz radio module
 *   0x4000_0500  KICK    UART to the kicker board
 */
#ifndef SKUBA_FPGA_REGS_H
#define SKUBA_FPGA_REGS_H

#define FPGA_BASE 0x40000000u

/* SYS */
#define FPGA_SYS_ID 0x000u             /* RO  0x534B4231 ("SKB1") */
#define FPGA_SYS_TIME_US 0x004u        /* RO  free-running microsecond counter */
#define FPGA_SYS_TICK 0x008u           /* R/W1C bit0 PENDING: a 600 Hz period began */
#define FPGA_SYS_TICK_OVERRUNS 0x00Cu  /* RO  periods begun while PENDING was still set */
#define FPGA_SYS_TICK_CLOCKS 0x010u    /* RW  tick period in 30 MHz clocks (reset 50000) */
#define FPGA_SYS_WDT_KICK 0x014u       /* WO  write FPGA_WDT_KICK_KEY to restart the watchdog */
#define FPGA_SYS_WDT_TIMEOUT_US 0x018u /* RW timeout; 0 disables (reset 5000) */
#define FPGA_SYS_WDT_STATUS 0x01Cu     /* RO  bit0 EXPIRED (latched until reset), bit1 GATES_FORCED_OFF */
#define FPGA_SYS_LATCH 0x020u          /* WO  write 1: latch encoder, hall and ADC registers */
#define FPGA_SYS_SWITCHES 0x024u       /* RO  bits 3..0 robot id, bit 4 team (1 = yellow), bit 5 e-stop */
#define FPGA_SYS_DEADTIME 0x028u       /* RW  dead-time in clocks, all phases (reset 15) */

#define FPGA_ID_VALUE 0x534B4231u
#define FPGA_WDT_KICK_KEY 0x5AFEu
#define FPGA_SYS_TICK_PENDING 0x1u
#define FPGA_SYS_WDT_EXPIRED 0x1u
#define FPGA_SYS_SWITCHES_ESTOP 0x20u

/* MOTOR n at 0x100 + 0x40 * n */
#define FPGA_MOTOR_BLOCK(n) (0x100u + 0x40u * (unsigned)(n))
#define FPGA_MOTOR_CTRL 0x00u           /* RW  bits 1..0 DRIVE: 0 off, 1 forward, 2 reverse (shadow, tick) */
#define FPGA_MOTOR_DUTY 0x04u           /* RW  high time per PWM period in clocks, 0..1500 (shadow, tick) */
#define FPGA_MOTOR_HALL 0x08u           /* RO* bits 2..0 filtered hall, bit 8 INVALID (latched) */
#define FPGA_MOTOR_HALL_BAD 0x0Cu       /* RO* bits 15..0 impossible-transition count */
#define FPGA_MOTOR_HALL_EDGES 0x10u     /* RO* bits 15..0 valid edge count */
#define FPGA_MOTOR_HALL_LAST_US 0x14u   /* RO* time of the latest valid edge */
#define FPGA_MOTOR_HALL_PERIOD_US 0x18u /* RO* time between the latest two valid edges */
#define FPGA_MOTOR_ENC_COUNT 0x1Cu      /* RO* bits 15..0 quadrature count (wheels only) */
#define FPGA_MOTOR_ENC_ERRORS 0x20u     /* RO* bits 15..0 illegal-transition count */
#define FPGA_MOTOR_FAULT_CLEAR 0x24u    /* WO  write 1: clear INVALID */
/* RO*: value captured by the latest FPGA_SYS_LATCH write */

#define FPGA_MOTOR_CTRL_DRIVE_MASK 0x3u
#define FPGA_MOTOR_HALL_STATE_MASK 0x7u
#define FPGA_MOTOR_HALL_INVALID 0x100u

/* ADC: result of channel c at 0x300 + 4 * c, bits 11..0, captured by FPGA_SYS_LATCH */
#define FPGA_ADC_RESULT(c) (0x300u + 4u * (unsigned)(c))

/* UARTs at 0x400 (radio, 115200 8N1... see docs) and 0x500 (kicker link) */
#define FPGA_UART_RADIO 0x400u
#define FPGA_UART_KICKER 0x500u
#define FPGA_UART_DATA 0x00u       /* read: pops one received byte; write: pushes one byte to send */
#define FPGA_UART_STATUS 0x04u     /* RO bit0 RX_AVAIL, bit1 TX_FULL, bit2 RX_OVERRUN (latched) */
#define FPGA_UART_DIVISOR 0x08u    /* RW clocks per bit (reset 0: the UART is idle until set) */
#define FPGA_UART_RX_DROPPED 0x0Cu /* RO bits 15..0 received bytes dropped (FIFO full), wrapping */
#define FPGA_UART_RX_AVAIL 0x1u
#define FPGA_UART_TX_FULL 0x2u
#define FPGA_UART_RX_OVERRUN 0x4u
/* Divisors at 30 MHz: radio module 115200 baud (260, +0.16 %), kicker link 460800 baud
 * (65, +0.16 %). */
#define FPGA_UART_RADIO_DIVISOR 260u
#define FPGA_UART_KICKER_DIVISOR 65u

#endif
