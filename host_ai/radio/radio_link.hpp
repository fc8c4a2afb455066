// The host's side of the radio: commands to exact on-air frames, feedback frames back.
//
// Encoding and decoding use the firmware's own codec (firmware/robot/radio.h), so the
// bytes published on SKUBA_RADIO_CMD_<TEAM> are exactly what the robot's parser reads.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "common/team.hpp"
#include "skuba/radio_frame_t.hpp"
#include "skuba/robot_feedback_t.hpp"

namespace skuba::ai {

// What the AI wants from one robot for the next frame, in SI units, robot frame.
struct RadioCommand {
    int robot_id = 0;
    double vx_m_s = 0.0;      // forward
    double vy_m_s = 0.0;      // to the left
    double omega_rad_s = 0.0; // counter-clockwise
    double dribbler_rpm = 0.0;
    KickKind kick = KickKind::None;
    double kick_power = 0.0; // 0..1 of the kicker's maximum pulse
    bool kick_on_breakbeam = true;
    bool charge = true;        // keep the capacitor charged
    bool stop = false;         // every motor off (halt)
    bool clear_faults = false; // clear the robot's latched faults whose cause is gone
};

// A robot's telemetry frame (docs/radio_protocol.md): latched faults and the low bits of
// its wrapping link counters.
struct RobotTelemetry {
    int robot_id = 0;
    std::array<std::uint16_t, 5> motor_faults{}; // MOTOR_FAULT_* per motor, 4 = dribbler
    std::uint8_t kicker_faults = 0;
    std::uint16_t radio_rejected = 0;
    std::uint16_t radio_bytes_lost = 0;
    std::uint16_t radio_timeouts = 0;
    std::uint16_t kicker_rejected = 0;
    std::uint16_t kicker_bytes_lost = 0;
    std::uint8_t kicker_link_losses = 0;
    std::uint8_t tick_overruns = 0;
    std::uint8_t radio_repeated = 0;
};

// The section 3.5 correction of body velocities (host_ai/calibration): the command sent is
// E^-1 * (vx, vy, omega), row-major e_inverse, then the translation scaled down to
// max_speed_m_s and omega clamped to max_omega_rad_s.
struct BodyCorrection {
    std::array<double, 9> e_inverse = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    double max_speed_m_s = 3.5;
    double max_omega_rad_s = 10.0;
};

class RadioLink {
public:
    explicit RadioLink(int team) : team_(team) {}

    // Applied to every body-velocity command from now on (nullopt: none).
    void set_body_correction(std::optional<BodyCorrection> c) { correction_ = c; }
    const std::optional<BodyCorrection> &body_correction() const { return correction_; }

    // The frame for one robot, with the next sequence number of that robot. Values
    // beyond the protocol's ranges are clamped (docs/radio_protocol.md).
    skuba::radio_frame_t encode(const RadioCommand &cmd, int64_t utime);

    // A feedback frame of this team, decoded into SI units; nullopt for a frame that
    // the firmware's decoder rejects or that belongs to the other team.
    std::optional<skuba::robot_feedback_t> decode_feedback(const skuba::radio_frame_t &frame) const;

    // A telemetry frame of this team; nullopt otherwise (a feedback frame included).
    std::optional<RobotTelemetry> decode_telemetry(const skuba::radio_frame_t &frame) const;

    uint64_t sent() const { return sent_; }

private:
    int team_;
    std::optional<BodyCorrection> correction_;
    uint8_t sequence_[16] = {};
    uint64_t sent_ = 0;
};

} // namespace skuba::ai
