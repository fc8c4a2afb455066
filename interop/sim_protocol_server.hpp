// The league's simulation protocol in front of the project's simulator
// (docs/ssl_interop.md). Only LCM on a Bus behind it:
//   SimulatorCommand (UDP 10300) -> sim_control_t on channel::kSimControl, answered with
//       SimulatorResponse; every field the simulator cannot do is answered with a
//       SimulatorError naming it.
//   RobotControl (UDP 10301 blue, 10302 yellow) -> one radio_frame_t per robot on
//       channel::radio_command(team), encoded by host_ai/radio's RadioLink with the
//       firmware's codec (the frame the project's AI would send), answered with
//       RobotControlResponse (ball contact from the robots' decoded feedback on
//       channel::radio_feedback(team), errors).
// The simulation protocol is in m, m/s, rad, rad/s (like LCM): positions pass unchanged;
// RadioLink turns m/s into the radio's mm/s. Global velocities are turned into the robot
// frame here, at the robot's latest heading (ground truth, else vision).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/team.hpp"
#include "host_ai/radio/radio_link.hpp"
#include "interop/datagram_stats.hpp"
#include "interop/ssl_facts.hpp"
#include "interop/udp_socket.hpp"
#include "lcm_types/bus/bus.hpp"
#include "skuba/ground_truth_t.hpp"
#include "skuba/robot_feedback_t.hpp"
#include "skuba/sim_control_t.hpp"
#include "skuba/sim_realism_t.hpp"
#include "skuba/vision_detection_t.hpp"
#include "ssl_simulation_control.pb.h"
#include "ssl_simulation_robot_control.pb.h"
#include "ssl_simulation_robot_feedback.pb.h"

namespace skuba::interop {

struct SimProtocolOptions {
    std::uint16_t control_port = 10300;
    std::uint16_t blue_port = 10301;
    std::uint16_t yellow_port = 10302;
    std::uint32_t bind_address_be = 0; // every interface
    bool allow_remote_control = false; // SimulatorCommand from other hosts than loopback
    bool tournament_mode = false;      // each port serves only the first source it hears from
    std::size_t max_datagram_bytes = 16384;
    RobotModel robot;
    skuba::sim_realism_t initial_realism{}; // the simulator's realism at start
};

// One RobotCommand turned into the project's radio command for that robot.
struct CommandContext {
    const RobotModel *robot = nullptr;
    std::optional<double> heading_rad; // needed by global velocities
    ai::RadioCommand previous;         // unset fields keep these values
};
ai::RadioCommand to_radio_command(const RobotCommand &cmd, const CommandContext &ctx,
                                  std::vector<SimulatorError> &errors);

// The body twist (robot frame) that wheel surface speeds (m/s, front right, back right,
// back left, front left; + pushes the robot counter-clockwise) imply, least squares over
// the four wheels.
struct Twist {
    double vx_m_s;
    double vy_m_s;
    double omega_rad_s;
};
Twist twist_from_wheels(const MoveWheelVelocity &w, const RobotModel &robot);
// The project's wheel index for the league's wheel names, by the wheels' angles.
// 0 front_right, 1 back_right, 2 back_left, 3 front_left.
std::array<int, 4> league_wheel_order(const RobotModel &robot);

// Every field of `msg` and its sub-messages that this build does not know (a newer
// protocol), one error each.
void report_unknown_fields(const google::protobuf::Message &msg, const std::string &path,
                           std::vector<SimulatorError> &errors);

SimulatorError make_error(const std::string &code, const std::string &message);

class SimProtocolServer {
public:
    // Without sockets: call handle_* with received datagrams (tests, other transports).
    SimProtocolServer(Bus &bus, const SimProtocolOptions &options);

    // A SimulatorCommand from `from`; returns the serialised SimulatorResponse, or nullopt
    // for a datagram that is dropped (undecodable, oversize or refused).
    std::optional<std::string> handle_control(const std::uint8_t *data, std::size_t len,
                                              const Endpoint &from);
    // A RobotControl for `team`; returns the serialised RobotControlResponse or nullopt.
    std::optional<std::string> handle_robot_control(Team team, const std::uint8_t *data, std::size_t len,
                                                    const Endpoint &from);

    const DatagramStats &control_stats() const { return control_stats_; }
    const DatagramStats &robot_stats(Team t) const { return robot_stats_[team_index(t)]; }
    std::uint64_t errors_answered() const { return errors_answered_; }

private:
    bool admit(std::optional<Endpoint> &owner, const Endpoint &from, DatagramStats &stats);
    void on_truth(const skuba::ground_truth_t &m);
    void on_vision(const skuba::vision_detection_t &m);
    void on_feedback(Team team, const skuba::radio_frame_t &f);
    void apply_realism(const SimulatorConfig &config, std::vector<SimulatorError> &errors,
                       skuba::sim_control_t &out);

    Bus &bus_;
    SimProtocolOptions options_;
    std::array<ai::RadioLink, 2> links_{ai::RadioLink(0), ai::RadioLink(1)};
    std::optional<skuba::ground_truth_t> truth_;
    std::array<std::array<std::optional<double>, kRobotsPerTeam>, 2> vision_heading_{};
    std::array<std::array<std::optional<bool>, kRobotsPerTeam>, 2> ball_contact_{};
    std::array<std::array<ai::RadioCommand, kRobotsPerTeam>, 2> last_command_{};
    skuba::sim_realism_t realism_{};
    std::optional<Endpoint> control_owner_;
    std::array<std::optional<Endpoint>, 2> robot_owner_;
    DatagramStats control_stats_;
    std::array<DatagramStats, 2> robot_stats_;
    std::uint64_t errors_answered_ = 0;
    std::int64_t utime_ = 0;
};

} // namespace skuba::interop
