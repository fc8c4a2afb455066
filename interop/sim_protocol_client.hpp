// The project's AI in front of any simulator that speaks the league's simulation
// protocol (docs/ssl_interop.md): the AI's exact radio frames on
// channel::radio_command(team) are decoded with the firmware's codec
// (firmware/robot/radio.h) and sent as RobotControl to the simulator's team port; its
// RobotControlResponse (ball contact, errors) is counted.
//   radio body mode  mm/s, mrad/s -> MoveLocalVelocity m/s, rad/s (here)
//   radio wheel mode crad/s       -> MoveWheelVelocity m/s (x wheel radius, here)
//   kick power 0..1               -> kick_speed = power x kick_speed_full_power_m_s
//   chip                          -> kick_angle = the robot's chip angle
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/team.hpp"
#include "interop/datagram_stats.hpp"
#include "interop/sim_protocol_server.hpp"
#include "interop/udp_socket.hpp"
#include "lcm_types/bus/bus.hpp"
#include "skuba/radio_frame_t.hpp"
#include "ssl_simulation_robot_control.pb.h"

namespace skuba::interop {

struct SimProtocolClientOptions {
    Team team = Team::Blue;
    Endpoint simulator = parse_endpoint("127.0.0.1:10301"); // the team's RobotControl port
    RobotModel robot;                                       // wheel geometry, chip angle
    double kick_speed_full_power_m_s = 8.0;                 // the AI's kick power scale
    std::size_t max_datagram_bytes = 16384;
};

// One radio command frame -> RobotCommand; nullopt for a frame the firmware's decoder
// rejects, of another team, or in a mode the protocol cannot express (duty).
std::optional<RobotCommand> robot_command_from_frame(const skuba::radio_frame_t &frame, Team team,
                                                     const SimProtocolClientOptions &options);

class SimProtocolClient {
public:
    // Without a socket: take_pending() gives what would be sent (tests).
    SimProtocolClient(Bus &bus, const SimProtocolClientOptions &options, bool open_socket = true);

    // Sends the commands collected since the last flush as one RobotControl; reads every
    // waiting response. Returns the number of commands sent.
    int flush();
    // The collected commands as one RobotControl, emptied.
    RobotControl take_pending();
    // Feeds one received datagram (a RobotControlResponse).
    void handle_response(const std::uint8_t *data, std::size_t len);
    int fd() const { return socket_ ? socket_->fd() : -1; }

    const DatagramStats &stats() const { return stats_; }
    std::uint64_t frames_rejected() const { return frames_rejected_; }
    std::uint64_t simulator_errors() const { return simulator_errors_; }
    const std::string &last_error() const { return last_error_; }
    // Ball contact as the simulator last reported it per robot.
    std::optional<bool> ball_contact(int robot_id) const;

private:
    void on_frame(const skuba::radio_frame_t &f);

    SimProtocolClientOptions options_;
    std::optional<UdpSocket> socket_;
    std::vector<std::uint8_t> buffer_;
    std::array<std::optional<RobotCommand>, kRobotsPerTeam> pending_;
    std::array<std::optional<bool>, kRobotsPerTeam> contact_{};
    DatagramStats stats_;
    std::uint64_t frames_rejected_ = 0;
    std::uint64_t simulator_errors_ = 0;
    std::string last_error_;
};

} // namespace skuba::interop
