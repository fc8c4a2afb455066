#include "interop/sim_protocol_client.hpp"
#include "interop/parse.hpp"

#include "common/channels.hpp"
#include "ssl_simulation_robot_feedback.pb.h"

extern "C" {
#include "robot/radio.h"
}

namespace skuba::interop {

std::optional<RobotCommand> robot_command_from_frame(const skuba::radio_frame_t &frame, Team team,
                                                     const SimProtocolClientOptions &options)
{
    radio_command_t c;
    if (frame.payload.empty() ||
        radio_decode_command(frame.payload.data(), frame.payload.size(), &c) != RADIO_OK ||
        c.team != static_cast<std::uint8_t>(team_index(team))) {
        return std::nullopt;
    }
    RobotCommand out;
    out.set_id(c.robot_id);
    RobotMoveCommand *move = out.mutable_move_command();
    switch (c.mode) {
    case RADIO_MODE_STOP: {
        MoveLocalVelocity *v = move->mutable_local_velocity();
        v->set_forward(0.0f);
        v->set_left(0.0f);
        v->set_angular(0.0f);
        out.set_dribbler_speed(0.0f);
        return out;
    }
    case RADIO_MODE_BODY: {
        MoveLocalVelocity *v = move->mutable_local_velocity();
        v->set_forward(static_cast<float>(c.vx_mm_s / 1000.0));
        v->set_left(static_cast<float>(c.vy_mm_s / 1000.0));
        v->set_angular(static_cast<float>(c.omega_mrad_s / 1000.0));
        break;
    }
    case RADIO_MODE_WHEEL: {
        const std::array<int, 4> idx = league_wheel_order(options.robot);
        std::array<float, 4> v{};
        for (int k = 0; k < 4; ++k) {
            v[static_cast<std::size_t>(k)] = static_cast<float>(
                c.wheel_crad_s[idx[static_cast<std::size_t>(k)]] / 100.0 * options.robot.wheel_radius_m);
        }
        MoveWheelVelocity *w = move->mutable_wheel_velocity();
        w->set_front_right(v[0]);
        w->set_back_right(v[1]);
        w->set_back_left(v[2]);
        w->set_front_left(v[3]);
        break;
    }
    default:
        return std::nullopt; // duty cycles have no counterpart in the protocol
    }
    out.set_dribbler_speed(static_cast<float>(c.dribbler_rpm));
    if (c.kick_device != RADIO_KICK_NONE && c.kick_power > 0) {
        out.set_kick_speed(static_cast<float>(c.kick_power / 255.0 * options.kick_speed_full_power_m_s));
        out.set_kick_angle(c.kick_device == RADIO_KICK_CHIP ? static_cast<float>(options.robot.chip_angle_deg)
                                                            : 0.0f);
    }
    return out;
}

SimProtocolClient::SimProtocolClient(Bus &bus, const SimProtocolClientOptions &options, bool open_socket)
    : options_(options)
{
    buffer_.reserve(options_.max_datagram_bytes + 1);
    if (open_socket) {
        socket_.emplace(UdpSocket::bound(Endpoint{0, 0}));
    }
    bus.subscribe<skuba::radio_frame_t>(channel::radio_command(options_.team),
                                        [this](const skuba::radio_frame_t &f) { on_frame(f); });
}

void SimProtocolClient::on_frame(const skuba::radio_frame_t &f)
{
    std::optional<RobotCommand> c = robot_command_from_frame(f, options_.team, options_);
    if (!c) {
        ++frames_rejected_;
        return;
    }
    pending_[c->id()] = std::move(*c);
}

RobotControl SimProtocolClient::take_pending()
{
    RobotControl rc;
    for (std::optional<RobotCommand> &c : pending_) {
        if (c) {
            *rc.add_robot_commands() = std::move(*c);
            c.reset();
        }
    }
    return rc;
}

int SimProtocolClient::flush()
{
    int sent = 0;
    if (socket_) {
        const RobotControl rc = take_pending();
        if (rc.robot_commands_size() > 0) {
            const std::string bytes = rc.SerializeAsString();
            if (socket_->send_to(bytes.data(), bytes.size(), options_.simulator)) {
                ++stats_.sent;
                sent = rc.robot_commands_size();
            } else {
                ++stats_.send_failed;
            }
        }
        while (const std::optional<Datagram> d = socket_->receive(buffer_)) {
            if (d->truncated) {
                ++stats_.received;
                ++stats_.oversize;
                continue;
            }
            handle_response(buffer_.data(), d->size);
        }
    }
    return sent;
}

void SimProtocolClient::handle_response(const std::uint8_t *data, std::size_t len)
{
    ++stats_.received;
    if (len > options_.max_datagram_bytes) {
        ++stats_.oversize;
        return;
    }
    RobotControlResponse r;
    if (!parse_datagram(r, data, len)) {
        ++stats_.undecodable;
        return;
    }
    ++stats_.accepted;
    for (const RobotFeedback &f : r.feedback()) {
        if (f.id().id() < static_cast<unsigned>(kRobotsPerTeam) && f.has_dribbler_ball_contact()) {
            contact_[f.id().id()] = f.dribbler_ball_contact();
        }
    }
    simulator_errors_ += static_cast<std::uint64_t>(r.errors_size());
    if (r.errors_size() > 0) {
        last_error_ = r.errors(r.errors_size() - 1).code() + ": " + r.errors(r.errors_size() - 1).message();
    }
}

std::optional<bool> SimProtocolClient::ball_contact(int robot_id) const
{
    if (robot_id < 0 || robot_id >= kRobotsPerTeam) {
        return std::nullopt;
    }
    return contact_[static_cast<std::size_t>(robot_id)];
}

} // namespace skuba::interop
