#include "sim/radio_channel.hpp"

#include <algorithm>
#include <cmath>

#include "sim/random.hpp"

namespace skuba::sim {

RadioChannel::RadioChannel(const RadioChannelConfig &config, std::uint64_t run_seed, std::uint64_t channel_id)
    : config_(config), rng_(make_rng(run_seed, stream::kRadioBase + channel_id))
{
}

void RadioChannel::schedule(RadioDelivery d)
{
    const std::int64_t t = d.time_us;
    queue_.emplace(std::make_pair(t, insertion_++), std::move(d));
}

std::uint64_t RadioChannel::send(std::int64_t time_us, std::vector<std::uint8_t> payload)
{
    const std::uint64_t seq = next_sequence_++;
    ++stats_.sent;
    // Fixed draw order per frame, whatever happens to it.
    const double u_loss = uniform01(rng_);
    const double u_dup = uniform01(rng_);
    const double u_reorder = uniform01(rng_);
    const double u_jitter = uniform01(rng_);
    const auto arrival = time_us + static_cast<std::int64_t>(
                                       std::llround((config_.latency_s + u_jitter * config_.jitter_s) * 1e6));

    if (held_) { // this frame overtakes the held one
        RadioDelivery d = std::move(held_->delivery);
        d.time_us = std::max(d.time_us, arrival) + 1;
        held_.reset();
        schedule(std::move(d));
    }
    if (u_loss < config_.loss_probability) {
        ++stats_.lost;
        return seq;
    }
    RadioDelivery d{arrival, seq, std::move(payload)};
    if (u_reorder < config_.reorder_probability) {
        ++stats_.reordered;
        held_ = Held{std::move(d), time_us};
        return seq;
    }
    if (u_dup < config_.duplicate_probability) {
        ++stats_.duplicated;
        RadioDelivery copy = d;
        copy.time_us += static_cast<std::int64_t>(std::llround(config_.duplicate_delay_s * 1e6));
        schedule(std::move(copy));
    }
    schedule(std::move(d));
    return seq;
}

std::vector<RadioDelivery> RadioChannel::receive(std::int64_t time_us)
{
    if (held_ && time_us >= held_->sent_us +
                                static_cast<std::int64_t>(std::llround(config_.reorder_hold_max_s * 1e6))) {
        RadioDelivery d = std::move(held_->delivery);
        held_.reset();
        schedule(std::move(d));
    }
    std::vector<RadioDelivery> out;
    while (!queue_.empty() && queue_.begin()->first.first <= time_us) {
        out.push_back(std::move(queue_.begin()->second));
        queue_.erase(queue_.begin());
    }
    return out;
}

} // namespace skuba::sim
