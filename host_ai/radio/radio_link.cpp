#include "host_ai/radio/radio_link.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

extern "C" {
#include "robot/radio.h"
}

namespace skuba::ai {

namespace {

int16_t clamp_round(double v, int limit)
{
    const double r = std::round(v);
    return static_cast<int16_t>(std::clamp(r, -static_cast<double>(limit), static_cast<double>(limit)));
}

} // namespace

skuba::radio_frame_t RadioLink::encode(const RadioCommand &cmd, int64_t utime)
{
    if (cmd.robot_id < 0 || cmd.robot_id > static_cast<int>(RADIO_ROBOT_ID_MAX)) {
        throw std::invalid_argument("RadioLink::encode: robot id out of range");
    }
    radio_command_t c;
    radio_command_stop(&c, static_cast<uint8_t>(team_), static_cast<uint8_t>(cmd.robot_id));
    c.sequence = sequence_[cmd.robot_id]++;
    c.clear_faults = cmd.clear_faults;
    if (!cmd.stop) {
        c.mode = RADIO_MODE_BODY;
        double vx = cmd.vx_m_s, vy = cmd.vy_m_s, w = cmd.omega_rad_s;
        if (correction_) {
            const std::array<double, 9> &m = correction_->e_inverse;
            const double sx = m[0] * vx + m[1] * vy + m[2] * w;
            const double sy = m[3] * vx + m[4] * vy + m[5] * w;
            const double sw = m[6] * vx + m[7] * vy + m[8] * w;
            const double speed = std::hypot(sx, sy);
            const double scale =
                speed > correction_->max_speed_m_s ? correction_->max_speed_m_s / speed : 1.0;
            vx = std::isfinite(sx) ? sx * scale : 0.0;
            vy = std::isfinite(sy) ? sy * scale : 0.0;
            w = std::isfinite(sw)
                    ? std::clamp(sw, -correction_->max_omega_rad_s, correction_->max_omega_rad_s)
                    : 0.0;
        }
        c.vx_mm_s = clamp_round(vx * 1000.0, RADIO_VXY_MAX_MM_S);
        c.vy_mm_s = clamp_round(vy * 1000.0, RADIO_VXY_MAX_MM_S);
        c.omega_mrad_s = clamp_round(w * 1000.0, RADIO_OMEGA_MAX_MRAD_S);
        c.dribbler_rpm = clamp_round(cmd.dribbler_rpm, RADIO_DRIBBLER_MAX_RPM);
        c.charge_enable = cmd.charge;
        if (cmd.kick != KickKind::None) {
            c.kick_device = cmd.kick == KickKind::Chip ? RADIO_KICK_CHIP : RADIO_KICK_STRAIGHT;
            c.kick_trigger = cmd.kick_on_breakbeam ? RADIO_TRIGGER_BREAKBEAM : RADIO_TRIGGER_IMMEDIATE;
            c.kick_power = static_cast<uint8_t>(std::clamp(std::round(cmd.kick_power * 255.0), 1.0, 255.0));
        }
    }
    skuba::radio_frame_t f;
    f.utime = utime;
    f.team = static_cast<int8_t>(team_);
    f.robot_id = static_cast<int8_t>(cmd.robot_id);
    f.direction = skuba::radio_frame_t::DIR_HOST_TO_ROBOT;
    f.sequence = static_cast<int32_t>(sent_++);
    f.payload.resize(RADIO_COMMAND_BYTES);
    if (radio_encode_command(&c, f.payload.data()) != RADIO_OK) {
        throw std::logic_error("RadioLink::encode: the codec refused a clamped command");
    }
    f.length = static_cast<int16_t>(f.payload.size());
    return f;
}

std::optional<skuba::robot_feedback_t> RadioLink::decode_feedback(const skuba::radio_frame_t &frame) const
{
    radio_feedback_t fb;
    if (frame.payload.empty() ||
        radio_decode_feedback(frame.payload.data(), frame.payload.size(), &fb) != RADIO_OK ||
        fb.team != team_) {
        return std::nullopt;
    }
    skuba::robot_feedback_t m;
    m.utime = frame.utime;
    m.team = static_cast<int8_t>(fb.team);
    m.robot_id = static_cast<int8_t>(fb.robot_id);
    m.ack_sequence = fb.ack_sequence;
    for (int w = 0; w < 4; ++w) {
        m.wheel_speed[w] = static_cast<float>(fb.wheel_crad_s[w] / 100.0);
    }
    m.vx = static_cast<float>(fb.vx_mm_s / 1000.0);
    m.vy = static_cast<float>(fb.vy_mm_s / 1000.0);
    m.omega = static_cast<float>(fb.omega_mrad_s / 1000.0);
    m.battery_v = static_cast<float>(fb.battery_mv / 1000.0);
    m.capacitor_v = static_cast<float>(fb.capacitor_v);
    m.ball_in_beam = (fb.status & RADIO_STATUS_BALL) != 0;
    m.fault_flags = fb.fault_flags;
    return m;
}

std::optional<RobotTelemetry> RadioLink::decode_telemetry(const skuba::radio_frame_t &frame) const
{
    radio_telemetry_t t;
    if (frame.payload.empty() ||
        radio_decode_telemetry(frame.payload.data(), frame.payload.size(), &t) != RADIO_OK ||
        t.team != team_) {
        return std::nullopt;
    }
    RobotTelemetry m;
    m.robot_id = t.robot_id;
    for (std::size_t i = 0; i < m.motor_faults.size(); ++i) {
        m.motor_faults[i] = t.motor_faults[i];
    }
    m.kicker_faults = t.kicker_faults;
    m.radio_rejected = t.radio_rejected;
    m.radio_bytes_lost = t.radio_bytes_lost;
    m.radio_timeouts = t.radio_timeouts;
    m.kicker_rejected = t.kicker_rejected;
    m.kicker_bytes_lost = t.kicker_bytes_lost;
    m.kicker_link_losses = t.kicker_link_losses;
    m.tick_overruns = t.tick_overruns;
    m.radio_repeated = t.radio_repeated;
    return m;
}

} // namespace skuba::ai
