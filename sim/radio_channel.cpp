#include "sim/radio_channel.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "sim/random.hpp"

namespace skuba::sim {

RadioChannel::RadioChannel(const RadioChannelConfig &config, std::uint64_t run_seed, std::uint64_t channel_id)
    : config_(config), rng_(make_rng(run_seed, stream::kRadioBase + channel_id))
{
}

namespace {

constexpr std::size_t kMaxSpareBuffers = 16;

} // namespace

void RadioChannel::schedule(RadioDelivery d)
{
    auto at = queue_.end();
    while (at != queue_.begin() && std::prev(at)->time_us > d.time_us) {
        --at;
    }
    queue_.insert(at, std::move(d));
}

void RadioChannel::keep_buffer(std::vector<std::uint8_t> &&buffer)
{
    if (buffer.capacity() > 0 && spare_.size() < kMaxSpareBuffers) {
        spare_.push_back(std::move(buffer));
    }
}

std::uint64_t RadioChannel::send(std::int64_t time_us, const std::uint8_t *data, std::size_t size)
{
    std::vector<std::uint8_t> payload;
    if (!spare_.empty()) {
        payload = std::move(spare_.back());
        spare_.pop_back();
    }
    payload.assign(data, data + size);
    return send(time_us, std::move(payload));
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
    std::vector<RadioDelivery> out;
    receive(time_us, out);
    return out;
}

void RadioChannel::receive(std::int64_t time_us, std::vector<RadioDelivery> &out)
{
    for (RadioDelivery &d : out) {
        keep_buffer(std::move(d.payload));
    }
    out.clear();
    if (held_ && time_us >= held_->sent_us +
                                static_cast<std::int64_t>(std::llround(config_.reorder_hold_max_s * 1e6))) {
        RadioDelivery d = std::move(held_->delivery);
        held_.reset();
        schedule(std::move(d));
    }
    std::size_t arrived = 0;
    while (arrived < queue_.size() && queue_[arrived].time_us <= time_us) {
        out.push_back(std::move(queue_[arrived]));
        ++arrived;
    }
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(arrived));
}

} // namespace skuba::sim
