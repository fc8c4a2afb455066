/*
 * The main board's 600 Hz robot loop: one struct per robot, any number per process.
 *
 * robot_step() is pure: one tick's inputs (latched sensors, received bytes, time) in,
 * the power stage commands and the bytes to send out. It runs, in a fixed order:
 *
 *   1. inputs      sensor snapshot, battery, e-stop, tick overruns, watchdog state
 *   2. radio       byte-fed parser; the newest command for this robot wins
 *   3. supervisor  arming, e-stop, command timeout, battery cut-off, fault collection
 *   4. kinematics  body velocity -> wheel speeds, all scaled together at the wheel limit
 *   5. controllers the five motor channels (four wheels, dribbler)
 *   6. outputs     drive and duty per motor, a feedback frame, the kicker command frame
 *
 * robot_app_tick() (robot_app.h) wraps it with the HAL calls and the watchdog kick.
 *
 * Safety rules (docs/robot.md):
 *   - boots disarmed: every motor off until the first valid command arrives;
 *   - no new command for 100 ms (a repeated sequence number is not new): brake the
 *     wheels to a standstill (speed loop at 0), dribbler and kicks off; after 1 s:
 *     motors off and the kicker discharges, until a new command (wrap-safe: IDLE does
 *     not end by itself);
 *   - battery below 13.2 V for 0.5 s: latched cut-off, motors off, kicker discharges;
 *   - e-stop switch: latched stop of everything; cleared only when the switch is released
 *     and a STOP command arrives;
 *   - a motor's fault stops that motor only; the others keep working; all are reported;
 *   - a command with CLEAR_FAULTS clears the motors' and the kicker's latched faults
 *     whose cause is gone (a cause still present faults again after its persistence);
 *     it never ends an e-stop or the battery cut-off.
 * Radio out: a feedback frame for each new command; without one for feedback_period_us,
 * a feedback frame anyway; a telemetry frame every telemetry_period_us in a tick that
 * sends no feedback. At most one frame per tick.
 */
#ifndef SKUBA_FW_APP_ROBOT_H
#define SKUBA_FW_APP_ROBOT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common/fixed.h"
#include "kicker/link.h"
#include "motor/motor_channel.h"
#include "robot/kinematics.h"
#include "robot/radio.h"
#include "skuba/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Per-tick byte budgets: the most bytes one tick parses (the rest waits in the UART's
 * FIFO for the next tick). They bound the tick's worst case (docs/firmware.md) and
 * still drain each link faster than it can legitimately fill: the radio UART at 115200
 * baud delivers at most 19.2 bytes per tick; the kicker board sends one 15-byte status
 * per 1 kHz tick, at most 30 bytes per main-board tick. */
#define ROBOT_RADIO_RX_MAX 32u
#define ROBOT_KICKER_RX_MAX 32u

typedef struct {
    uint8_t team; /* from the DIP switches */
    uint8_t robot_id;
    uint32_t command_timeout_us;   /* brake to stop (100 ms) */
    uint32_t discharge_timeout_us; /* motors off, kicker discharge (1 s) */
    uint16_t battery_cutoff_mv;    /* 13,200 mV (3.3 V per cell) */
    uint32_t battery_cutoff_us;    /* below the cut-off this long: latch (0.5 s) */
    q16_t wheel_limit_rad_s_q16;   /* largest wheel speed the kinematics commands */
    uint8_t kicker_target_v;       /* capacitor target when charging is enabled */
    uint16_t kick_max_pulse_us;    /* pulse width at kick power 255 */
    motor_channel_config_t wheel;  /* configuration of each wheel channel */
    motor_channel_config_t dribbler;
    uint32_t feedback_period_us;  /* feedback at least this often (100 ms) */
    uint32_t telemetry_period_us; /* telemetry this often (500 ms) */
} robot_config_t;

/* One tick's inputs, as latched from the HAL. */
typedef struct {
    time_us_t now_us;
    hal_hall_t hall[HAL_MOTOR_COUNT];
    hal_encoder_t encoder[HAL_WHEEL_COUNT];
    uint16_t adc[HAL_ADC_CHANNELS];
    bool estop;
    bool watchdog_expired;
    uint32_t tick_overruns;
    uint32_t radio_rx_dropped;  /* hal_radio_rx_dropped: wrapping count */
    uint32_t kicker_rx_dropped; /* hal_kicker_rx_dropped */
    const uint8_t *radio_rx;    /* bytes received since the last tick */
    size_t radio_rx_len;        /* at most ROBOT_RADIO_RX_MAX are handled */
    const uint8_t *kicker_rx;
    size_t kicker_rx_len;
} robot_inputs_t;

typedef struct {
    uint8_t drive[HAL_MOTOR_COUNT]; /* hal_drive_t */
    uint16_t duty_clocks[HAL_MOTOR_COUNT];
    bool clear_hall_fault[HAL_MOTOR_COUNT];
    uint8_t radio_tx[RADIO_PAYLOAD_BYTES]; /* one feedback or telemetry frame */
    size_t radio_tx_len;                   /* 0: nothing to send this tick */
    uint8_t kicker_tx[KLINK_COMMAND_BYTES];
    size_t kicker_tx_len;
} robot_outputs_t;

typedef enum {
    ROBOT_DISARMED = 0, /* after power-up: nothing moves until a valid command */
    ROBOT_RUNNING = 1,  /* following commands */
    ROBOT_BRAKING = 2,  /* command timeout: wheels held at zero speed */
    ROBOT_IDLE = 3,     /* long timeout: motors off, kicker discharged */
    ROBOT_ESTOP = 4,    /* e-stop latched */
    ROBOT_BATTERY = 5   /* battery cut-off latched */
} robot_state_t;

typedef struct {
    robot_config_t cfg;
    radio_rx_t radio;
    kicker_driver_t kicker;
    motor_channel_t motor[HAL_MOTOR_COUNT];
    motor_channel_output_t motor_out[HAL_MOTOR_COUNT];
    uint8_t state;    /* robot_state_t */
    bool battery_low; /* below the cut-off now */
    time_us_t battery_low_since_us;
    uint32_t last_overruns;
    uint16_t sticky_faults;    /* RADIO_FAULT_* events kept until the next feedback frame */
    uint8_t ticks_since_rearm; /* 0..2: motors' faults are cleared on the first two */
    uint8_t clear_ticks;       /* ticks left of a radio fault clear (motors and kicker) */
    time_us_t last_feedback_us;
    time_us_t last_telemetry_us;
    uint32_t radio_timeouts; /* RUNNING -> BRAKING */
    uint32_t radio_rx_dropped;
    uint32_t kicker_rx_dropped;
    uint32_t tick_overruns;
    uint32_t ticks;
} robot_t;

/* Defaults of docs/robot.md for a robot with this identity. */
void robot_config_default(robot_config_t *cfg, uint8_t team, uint8_t robot_id);

/* Returns false for an invalid configuration (the robot then never arms). */
bool robot_init(robot_t *r, const robot_config_t *cfg, time_us_t now_us);

void robot_step(robot_t *r, const robot_inputs_t *in, robot_outputs_t *out);

/* The RADIO_FAULT_* bits the robot reports now. */
uint16_t robot_faults(const robot_t *r, time_us_t now_us);

/* The telemetry frame's contents now (latched faults, link counters). */
void robot_telemetry(const robot_t *r, time_us_t now_us, radio_telemetry_t *out);

#ifdef __cplusplus
}
#endif

#endif
