#include "sim/fil/fil_robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/fil/hal_bridge.hpp"
#include "sim/rounding.hpp"

namespace skuba::sim {

namespace {

constexpr std::uint32_t kWatchdogUs = 5000; // as robot_main.c / kicker_main.c
constexpr unsigned kHallSampleUs = 1;       // the FPGA samples the hall lines at 1 MHz

} // namespace

FirmwareRobot::FirmwareRobot(World &world, std::size_t index, std::int64_t now_us,
                             const std::function<void(robot_config_t &)> &configure)
    : world_(world), index_(index)
{
    RobotPlant &plant = world_.robot(index_);
    const std::uint32_t t = firmware_time(now_us);
    const hal_identity_t id{static_cast<std::uint8_t>(plant.id()), static_cast<std::uint8_t>(plant.team())};
    hal_sim_init(&hal_, id, t, kWatchdogUs);
    robot_config_t cfg;
    robot_config_default(&cfg, id.team, id.robot_id);
    if (configure) {
        configure(cfg);
    }
    if (!robot_init(&robot_, &cfg, t)) {
        throw std::runtime_error("FirmwareRobot: the robot firmware rejected its configuration");
    }
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        hall_capture_init(&hall_capture_[m], HALL_CAPTURE_FILTER_DEFAULT, plant.motor(m).hall());
        hal_.live.hall[m] = hal_hall_t{};
        hal_.live.hall[m].hall = hall_capture_[m].out.hall;
    }
    kicker_hal_sim_init(&kicker_hal_, t, KICKER_HAL_WATCHDOG_DEFAULT_US);
    kicker_config_t kcfg;
    kicker_config_default(&kcfg);
    kcfg.cap_mv_per_count = KICKER_HAL_CAP_MV_PER_COUNT;
    if (!kicker_app_init(&kicker_, &kcfg, &kicker_hal_)) {
        throw std::runtime_error("FirmwareRobot: the kicker firmware rejected its configuration");
    }
}

void FirmwareRobot::after_physics_step(std::int64_t start_us, std::int64_t end_us)
{
    RobotPlant &plant = world_.robot(index_);
    RobotSensors faulted;
    if (sensor_fault_) {
        faulted = plant.sensors();
        sensor_fault_(faulted);
    }
    const RobotSensors &s = sensor_fault_ ? faulted : plant.sensors();
    // Encoder counts and ADC results as they are; the hall registers come from the
    // capture core's model below.
    write_sensors_to_hal(s, &hal_);
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        hall_capture_t &hc = hall_capture_[m];
        if (hal_.out.hall_fault_clear[m]) {
            hall_capture_clear_fault(&hc);
            hal_.out.hall_fault_clear[m] = false;
        }
        // The hall lines change only at the step's edges; the glitch filter sees each
        // new state for filter_samples consecutive 1 us samples.
        for (const HallEdge &e : plant.motor(m).last_hall_edges()) {
            // An edge lies inside the step (0 <= time_s <= its length).
            const auto t_us = start_us + round_half_away(e.time_s * 1e6);
            for (unsigned k = 0; k < hc.filter_samples; ++k) {
                hall_capture_step(&hc, e.hall,
                                  firmware_time(t_us + static_cast<std::int64_t>(k * kHallSampleUs)));
            }
        }
        hal_hall_t &h = hal_.live.hall[m];
        h.hall = hc.out.hall;
        h.invalid_hall = hc.out.invalid_hall;
        h.bad_transitions = hc.out.bad_transitions;
        h.edges = hc.out.edges;
        h.last_edge_us = hc.out.last_edge_us;
        h.edge_period_us = hc.out.edge_period_us;
    }
    // The kicker board's capacitor ADC converts continuously; its breakbeam input.
    // Rounded to the nearest count (halves away from zero, as lround) and clamped to the
    // ADC's range; a count not above zero (or a NaN) reads 0.
    const double counts = s.capacitor_v * 1000.0 / KICKER_HAL_CAP_MV_PER_COUNT;
    kicker_hal_.cap_counts = counts >= static_cast<double>(KICKER_HAL_ADC_MAX)
                                 ? static_cast<std::uint16_t>(KICKER_HAL_ADC_MAX)
                             : counts > 0.0 ? static_cast<std::uint16_t>(round_half_away(counts))
                                            : std::uint16_t{0};
    ++kicker_hal_.cap_seq;
    kicker_hal_.breakbeam_blocked = s.breakbeam;
    hal_sim_set_time(&hal_, firmware_time(end_us));
}

std::optional<std::int64_t> FirmwareRobot::watchdog_deadline_in(std::int64_t start_us,
                                                                std::int64_t end_us) const
{
    if (hal_.watchdog_expired || hal_.watchdog_timeout_us == 0u) {
        return std::nullopt;
    }
    // The deadline in simulated time: the FPGA's clock is the simulated clock mod 2^32.
    const std::uint32_t left = hal_sim_watchdog_deadline_us(&hal_) - firmware_time(start_us);
    const std::int64_t deadline = start_us + static_cast<std::int64_t>(left);
    if (deadline > start_us && deadline <= end_us) {
        return deadline;
    }
    return std::nullopt;
}

void FirmwareRobot::watchdog_cut(std::int64_t now_us)
{
    hal_sim_set_time(&hal_, firmware_time(now_us));
    const RobotCommands power = read_commands_from_hal(&hal_);
    RobotPlant &plant = world_.robot(index_);
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        plant.set_motor_command(m, power.motor[m].drive, power.motor[m].duty_clocks);
    }
}

void FirmwareRobot::main_board_tick(std::int64_t now_us)
{
    hal_sim_set_time(&hal_, firmware_time(now_us));
    hal_sim_tick(&hal_);
    robot_inputs_t in;
    std::uint8_t radio_rx[ROBOT_RADIO_RX_MAX];
    std::uint8_t kicker_rx[ROBOT_KICKER_RX_MAX];
    // robot_app_tick in its halves, so that a recorder sees what robot_step saw; a
    // halted soft core runs nothing.
    if (!halted_ && robot_app_read_inputs(&hal_, &in, radio_rx, kicker_rx)) {
        robot_outputs_t out;
        robot_step(&robot_, &in, &out);
        robot_app_write_outputs(&hal_, &out);
        if (recorder_) {
            recorder_(in, out);
        }
        ++ticks_;
    }
    // The power stage: the firmware's drive and duty, every gate off after a watchdog
    // expiry. (The charger belongs to the kicker board.)
    const RobotCommands power = read_commands_from_hal(&hal_);
    RobotPlant &plant = world_.robot(index_);
    for (unsigned m = 0; m < HAL_MOTOR_COUNT; ++m) {
        plant.set_motor_command(m, power.motor[m].drive, power.motor[m].duty_clocks);
    }
    plant.set_deadtime_clocks(hal_.out.deadtime_clocks);
}

void FirmwareRobot::kicker_board_tick(std::int64_t now_us)
{
    // The serial link between the boards: bytes arrive within the tick (460800 baud
    // carries a 14-byte frame in 0.3 ms). An empty queue moves nothing (most ticks of one
    // direction or the other).
    std::uint8_t buf[HAL_SIM_QUEUE_BYTES];
    if (hal_.kicker_tx.count != 0u) {
        const std::size_t n = hal_sim_queue_pop(&hal_.kicker_tx, buf, sizeof buf);
        if (!kicker_link_cut_) {
            hal_sim_queue_push(&kicker_hal_.link_rx, buf, n);
        }
    }
    if (kicker_hal_.link_tx.count != 0u) {
        const std::size_t n = hal_sim_queue_pop(&kicker_hal_.link_tx, buf, sizeof buf);
        if (!kicker_link_cut_) {
            hal_sim_queue_push(&hal_.kicker_rx, buf, n);
        }
    }

    kicker_hal_sim_set_time(&kicker_hal_, firmware_time(now_us));
    kicker_hal_sim_tick(&kicker_hal_);
    kicker_app_tick(&kicker_hal_, &kicker_);

    RobotPlant &plant = world_.robot(index_);
    plant.set_charge_enable(kicker_hal_sim_charger_on(&kicker_hal_));
    for (unsigned coil = 0; coil < 2; ++coil) {
        if (kicker_hal_.pulses[coil] != pulses_seen_[coil]) {
            pulses_seen_[coil] = kicker_hal_.pulses[coil];
            plant.request_kick(coil == KICKER_HAL_COIL_CHIP ? KickKind::Chip : KickKind::Flat,
                               kicker_hal_.pulse_width_us * 1e-6);
        }
    }
}

void FirmwareRobot::radio_receive(const std::vector<std::uint8_t> &bytes)
{
    hal_sim_queue_push(&hal_.radio_rx, bytes.data(), bytes.size());
}

std::vector<std::uint8_t> FirmwareRobot::radio_transmit()
{
    std::vector<std::uint8_t> out;
    radio_transmit(out);
    return out;
}

void FirmwareRobot::radio_transmit(std::vector<std::uint8_t> &out)
{
    out.resize(hal_.radio_tx.count);
    out.resize(hal_sim_queue_pop(&hal_.radio_tx, out.data(), out.size()));
}

} // namespace skuba::sim
