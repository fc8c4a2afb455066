// Radio channel model for byte frames, one direction: latency (+ uniform jitter), loss,
// duplication and reordering (a frame overtaken by the next one), all seeded.
// A link is two channels with their own streams (host -> robot, robot -> host).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <utility>
#include <vector>

namespace skuba::sim {

struct RadioChannelConfig {
    double latency_s = 0.004;
    double jitter_s = 0.0; // uniform extra delay 0..jitter
    double loss_probability = 0.0;
    double duplicate_probability = 0.0; // the copy arrives duplicate_delay_s later
    double reorder_probability = 0.0;   // held back until just after the next frame
    double duplicate_delay_s = 0.0005;
    double reorder_hold_max_s = 0.050; // a held frame is released after this if no next frame comes
};

struct RadioDelivery {
    std::int64_t time_us = 0;   // arrival
    std::uint64_t sequence = 0; // order in which the frame was sent on this channel
    std::vector<std::uint8_t> payload;
};

struct RadioChannelStats {
    std::uint64_t sent = 0;
    std::uint64_t lost = 0;
    std::uint64_t duplicated = 0;
    std::uint64_t reordered = 0;
};

class RadioChannel {
public:
    RadioChannel(const RadioChannelConfig &config, std::uint64_t run_seed, std::uint64_t channel_id);

    // Hands a frame to the radio at time_us; returns its sequence number.
    std::uint64_t send(std::int64_t time_us, std::vector<std::uint8_t> payload);
    // The same with the frame's bytes copied into a buffer the channel kept (see receive).
    std::uint64_t send(std::int64_t time_us, const std::uint8_t *data, std::size_t size);
    // Every frame that has arrived by time_us, in arrival order.
    std::vector<RadioDelivery> receive(std::int64_t time_us);
    // The same into `out`: what `out` held (an earlier receive's deliveries) goes first,
    // its payload buffers kept for later sends, so that a channel used with the same
    // `out` and the send above allocates nothing once it has warmed up.
    void receive(std::int64_t time_us, std::vector<RadioDelivery> &out);

    const RadioChannelStats &stats() const { return stats_; }
    const RadioChannelConfig &config() const { return config_; }
    std::size_t in_flight() const { return queue_.size() + (held_ ? 1u : 0u); }

private:
    void schedule(RadioDelivery d);
    void keep_buffer(std::vector<std::uint8_t> &&buffer);

    RadioChannelConfig config_;
    std::mt19937_64 rng_;
    std::uint64_t next_sequence_ = 0;
    // Frames in flight by arrival time, those of one time in the order scheduled (a new
    // frame goes after every one that arrives no later: nearly always at the end).
    std::vector<RadioDelivery> queue_;
    std::vector<std::vector<std::uint8_t>> spare_; // payload buffers for send
    struct Held {
        RadioDelivery delivery;
        std::int64_t sent_us;
    };
    std::optional<Held> held_;
    RadioChannelStats stats_;
};

// Channel ids for a team's link with one robot (stream ids of docs/simulator.md).
constexpr std::uint64_t radio_channel_id(int team, int robot_id, bool host_to_robot)
{
    return static_cast<std::uint64_t>((team * 16 + robot_id) * 2 + (host_to_robot ? 0 : 1));
}

struct RadioLink {
    RadioLink(const RadioChannelConfig &config, std::uint64_t run_seed, int team, int robot_id)
        : to_robot(config, run_seed, radio_channel_id(team, robot_id, true)),
          to_host(config, run_seed, radio_channel_id(team, robot_id, false))
    {
    }
    RadioChannel to_robot;
    RadioChannel to_host;
};

} // namespace skuba::sim
