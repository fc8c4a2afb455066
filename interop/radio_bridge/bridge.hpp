// skuba-radio-bridge's core: radio frames between LCM and a radio base station on a
// serial port.
//
//   channel::radio_command(team)  radio_frame_t  -> ToRobot frame   -> serial
//   serial -> FromRobot frame -> radio_frame_t (DIR_ROBOT_TO_HOST) -> channel::radio_feedback(team)
//
// The device may disappear (unplugged, base station reset): the bridge closes it,
// counts the frames it cannot send meanwhile, and reopens it with exponential back-off
// (backoff_min_ms doubling up to backoff_max_ms) until it is back.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "common/team.hpp"
#include "interop/radio_bridge/link_codec.hpp"
#include "interop/radio_bridge/serial_port.hpp"
#include "lcm_types/bus/bus.hpp"
#include "skuba/radio_frame_t.hpp"

namespace skuba::radio_bridge {

struct BridgeOptions {
    std::string device;
    int baud = 921600;
    Team team = Team::Blue;
    int backoff_min_ms = 50;
    int backoff_max_ms = 2000;
    int write_timeout_ms = 50;
};

struct BridgeStats {
    std::uint64_t to_robots = 0;       // frames written to the base station
    std::uint64_t from_robots = 0;     // frames from robots published on LCM
    std::uint64_t status_frames = 0;   // base station status frames
    std::uint64_t dropped_offline = 0; // commands while the device was away
    std::uint64_t dropped_invalid = 0; // commands that cannot be framed (length, id, team)
    std::uint64_t wrong_team = 0;      // frames from the base station for the other team
    std::uint64_t opens = 0;
    std::uint64_t open_failures = 0;
    std::uint64_t disconnects = 0;
    std::uint64_t bytes_in = 0;
    std::uint64_t bytes_out = 0;
};

class Bridge {
public:
    Bridge(Bus &bus, BridgeOptions opt);

    // Sends one command (also what the LCM subscription calls).
    void send(const skuba::radio_frame_t &frame);
    // Reopens the device when due, and reads for up to timeout_ms, publishing what arrives.
    void poll(int timeout_ms);

    bool device_open() const { return port_.is_open(); }
    const BridgeStats &stats() const { return stats_; }
    const DecodeStats &decode_stats() const { return decoder_.stats(); }
    const std::string &last_error() const { return error_; }
    // One line of link statistics for people.
    std::string report() const;

private:
    using Clock = std::chrono::steady_clock;
    void try_open();
    void lost(const std::string &why);

    Bus &bus_;
    BridgeOptions opt_;
    SerialPort port_;
    Decoder decoder_;
    BridgeStats stats_;
    std::string error_;
    int backoff_ms_;
    Clock::time_point next_open_{};
    std::int32_t rx_sequence_ = 0;
    std::string rx_;
};

} // namespace skuba::radio_bridge
