#include "interop/radio_bridge/bridge.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

#include "common/channels.hpp"

namespace skuba::radio_bridge {

Bridge::Bridge(Bus &bus, BridgeOptions opt)
    : bus_(bus), opt_(std::move(opt)), backoff_ms_(opt_.backoff_min_ms)
{
    bus_.subscribe<skuba::radio_frame_t>(channel::radio_command(opt_.team),
                                         [this](const skuba::radio_frame_t &f) { send(f); });
    try_open();
}

void Bridge::try_open()
{
    if (port_.open(opt_.device, opt_.baud)) {
        ++stats_.opens;
        decoder_.reset();
        backoff_ms_ = opt_.backoff_min_ms;
        error_.clear();
        return;
    }
    ++stats_.open_failures;
    error_ = port_.error();
    next_open_ = Clock::now() + std::chrono::milliseconds(backoff_ms_);
    backoff_ms_ = std::min(backoff_ms_ * 2, opt_.backoff_max_ms);
}

void Bridge::lost(const std::string &why)
{
    ++stats_.disconnects;
    error_ = why;
    port_.close();
    next_open_ = Clock::now() + std::chrono::milliseconds(backoff_ms_);
}

void Bridge::send(const skuba::radio_frame_t &frame)
{
    LinkFrame f;
    f.type = FrameType::ToRobot;
    f.team = static_cast<std::uint8_t>(frame.team);
    f.robot_id = frame.robot_id;
    f.sequence = static_cast<std::uint8_t>(frame.sequence & 0xFF);
    const std::size_t n = std::min<std::size_t>(
        frame.payload.size(), frame.length < 0 ? 0 : static_cast<std::size_t>(frame.length));
    f.payload.assign(frame.payload.begin(), frame.payload.begin() + static_cast<std::ptrdiff_t>(n));
    const auto bytes = (frame.team == team_index(opt_.team) && static_cast<std::size_t>(frame.length) == n)
                           ? encode_frame(f)
                           : std::nullopt;
    if (!bytes) {
        ++stats_.dropped_invalid;
        return;
    }
    if (!port_.is_open()) {
        ++stats_.dropped_offline;
        return;
    }
    if (!port_.write_all(*bytes, opt_.write_timeout_ms)) {
        ++stats_.dropped_offline;
        lost(port_.error());
        return;
    }
    stats_.bytes_out += bytes->size();
    ++stats_.to_robots;
}

void Bridge::poll(int timeout_ms)
{
    if (!port_.is_open()) {
        // wait for the back-off, within this call's time
        std::this_thread::sleep_until(
            std::min(next_open_, Clock::now() + std::chrono::milliseconds(timeout_ms)));
        if (Clock::now() >= next_open_) {
            try_open();
        }
        if (!port_.is_open()) {
            return;
        }
    }
    rx_.clear();
    const auto r = port_.read(rx_, timeout_ms);
    stats_.bytes_in += rx_.size();
    decoder_.feed(reinterpret_cast<const std::uint8_t *>(rx_.data()), rx_.size(), [this](const LinkFrame &f) {
        if (f.type == FrameType::Status) {
            ++stats_.status_frames;
            return;
        }
        if (f.type != FrameType::FromRobot || f.team != team_index(opt_.team)) {
            ++stats_.wrong_team;
            return;
        }
        skuba::radio_frame_t out;
        out.utime = bus_.time();
        out.team = static_cast<std::int8_t>(f.team);
        out.robot_id = static_cast<std::int8_t>(f.robot_id);
        out.direction = skuba::radio_frame_t::DIR_ROBOT_TO_HOST;
        out.sequence = rx_sequence_++;
        out.length = static_cast<std::int16_t>(f.payload.size());
        out.payload = f.payload;
        bus_.publish(channel::radio_feedback(opt_.team), out);
        ++stats_.from_robots;
    });
    if (r == SerialPort::Read::Gone || !port_.is_open()) {
        lost(port_.error());
    }
}

std::string Bridge::report() const
{
    const auto &d = decoder_.stats();
    char line[512];
    std::snprintf(
        line, sizeof line,
        "radio bridge %s: %s; to robots %llu, from robots %llu, status %llu; dropped offline %llu, "
        "invalid %llu; rx garbage %llu bytes (crc %llu, cobs %llu, length %llu, type %llu, oversize %llu); "
        "opened %llu, open failures %llu, lost %llu",
        opt_.device.c_str(), port_.is_open() ? "open" : "closed",
        static_cast<unsigned long long>(stats_.to_robots),
        static_cast<unsigned long long>(stats_.from_robots),
        static_cast<unsigned long long>(stats_.status_frames),
        static_cast<unsigned long long>(stats_.dropped_offline),
        static_cast<unsigned long long>(stats_.dropped_invalid),
        static_cast<unsigned long long>(d.garbage_bytes), static_cast<unsigned long long>(d.bad_crc),
        static_cast<unsigned long long>(d.bad_cobs), static_cast<unsigned long long>(d.bad_length),
        static_cast<unsigned long long>(d.bad_type), static_cast<unsigned long long>(d.oversize),
        static_cast<unsigned long long>(stats_.opens), static_cast<unsigned long long>(stats_.open_failures),
        static_cast<unsigned long long>(stats_.disconnects));
    return line;
}

} // namespace skuba::radio_bridge
