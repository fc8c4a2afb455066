// One simulated robot with its firmware in the loop.
//
// A robot is three things: the plant in the ODE world (motors, wheels, kicker, sensors),
// the main board (the firmware's robot_t driven through the sim side of the HAL) and the
// kicker board (the kicker firmware through the sim side of the kicker HAL). This class
// plays the FPGAs between them: it turns the plant's hall edges into the hall capture
// core's registers with the firmware's own reference model (firmware/motor/hall_capture),
// copies encoder counts and ADC results into the live registers, applies the power
// stage's drive and duty (forced off by the watchdog) to the motors, carries the serial
// link bytes between the boards, and turns the kicker board's charger and pulse outputs
// into the plant's capacitor and solenoid.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

extern "C" {
#include "app/kicker_app.h"
#include "app/robot_app.h"
#include "hal_sim.h"
#include "kicker_hal_sim.h"
#include "motor/hall_capture.h"
}
#include "sim/world.hpp"

namespace skuba::sim {

class FirmwareRobot {
public:
    // Boots both boards at simulated time now_us for the plant world.robot(index);
    // `configure` (if set) edits the robot's firmware configuration before robot_init.
    FirmwareRobot(World &world, std::size_t index, std::int64_t now_us,
                  const std::function<void(robot_config_t &)> &configure = {});

    // After each physics step [start_us, end_us]: the FPGA models see the step's hall
    // edges, encoder counts and ADC results.
    void after_physics_step(std::int64_t start_us, std::int64_t end_us);

    // The watchdog's cut, when it falls in (start_us, end_us] and has not happened yet:
    // the simulation ends a physics step there and calls watchdog_cut().
    std::optional<std::int64_t> watchdog_deadline_in(std::int64_t start_us, std::int64_t end_us) const;
    // The FPGA's watchdog expired at now_us: every gate off at once.
    void watchdog_cut(std::int64_t now_us);

    // The main board's 600 Hz timer fired at now_us: run one robot tick and apply its
    // power stage outputs to the plant.
    void main_board_tick(std::int64_t now_us);

    // The kicker board's 1 kHz timer fired: move the link bytes, run one kicker tick,
    // apply charger and pulse to the plant.
    void kicker_board_tick(std::int64_t now_us);

    // Radio bytes arriving at the robot's radio module / sent by it since the last call.
    void radio_receive(const std::vector<std::uint8_t> &bytes);
    std::vector<std::uint8_t> radio_transmit();
    // The same into `out` (replaced; its capacity kept).
    void radio_transmit(std::vector<std::uint8_t> &out);

    void set_estop(bool pressed) { hal_.estop = pressed; }
    // A crashed soft core: the main board's firmware stops running (its outputs stay as
    // last written); only the FPGA's watchdog stands between the motors and the supply.
    void set_soft_core_halted(bool halted) { halted_ = halted; }

    // Optional: called after every main-board tick with exactly what robot_step saw and
    // returned (tests/pil/robot/record_robot_trace.cpp records the inputs). The byte
    // pointers of the inputs are valid during the call only.
    // Fault injection (tests/hil/test_hil_fault_matrix.cpp, bench/soak): `fault` (if set)
    // edits a copy of the plant's sensor values after every physics step before the FPGA
    // registers and the kicker board's ADC see them (a frozen encoder, a current-sensor
    // offset, a battery dip, a capacitor reading); the plant itself is unchanged. Hall
    // lines are faulted in the motor model (Motor::set_hall_fault), not here.
    using SensorFault = std::function<void(RobotSensors &)>;
    void set_sensor_fault(SensorFault fault) { sensor_fault_ = std::move(fault); }
    // Fault injection: while cut, the bytes between the main board and the kicker board
    // are dropped in both directions (a broken cable).
    void set_kicker_link_cut(bool cut) { kicker_link_cut_ = cut; }

    using TickRecorder = std::function<void(const robot_inputs_t &, const robot_outputs_t &)>;
    void set_tick_recorder(TickRecorder recorder) { recorder_ = std::move(recorder); }

    std::size_t index() const { return index_; }
    const robot_t &firmware() const { return robot_; }
    const skuba_hal_t &hal() const { return hal_; }
    const kicker_app_t &kicker() const { return kicker_; }
    std::uint64_t ticks() const { return ticks_; }

    // Firmware time: the boards' free-running microsecond counters (they wrap).
    static std::uint32_t firmware_time(std::int64_t sim_us) { return static_cast<std::uint32_t>(sim_us); }

private:
    World &world_;
    std::size_t index_;
    skuba_hal_t hal_{};
    robot_t robot_{};
    skuba_kicker_hal_t kicker_hal_{};
    kicker_app_t kicker_{};
    std::array<hall_capture_t, HAL_MOTOR_COUNT> hall_capture_{};
    std::array<std::uint32_t, 2> pulses_seen_{};
    std::uint64_t ticks_ = 0;
    bool halted_ = false;
    bool kicker_link_cut_ = false;
    SensorFault sensor_fault_;
    TickRecorder recorder_;
};

} // namespace skuba::sim
