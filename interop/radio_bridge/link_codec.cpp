#include "interop/radio_bridge/link_codec.hpp"

#include "firmware/common/crc16.h"

namespace skuba::radio_bridge {

std::string cobs_encode(const std::uint8_t *data, std::size_t len)
{
    std::string out;
    out.reserve(len + len / 254 + 2);
    std::size_t code_at = out.size();
    out.push_back('\x01');
    std::uint8_t code = 1;
    for (std::size_t i = 0; i < len; ++i) {
        if (data[i] == 0) {
            out[code_at] = static_cast<char>(code);
            code_at = out.size();
            out.push_back('\x01');
            code = 1;
            continue;
        }
        out.push_back(static_cast<char>(data[i]));
        if (++code == 0xFF) {
            out[code_at] = static_cast<char>(code);
            code_at = out.size();
            out.push_back('\x01');
            code = 1;
        }
    }
    out[code_at] = static_cast<char>(code);
    return out;
}

std::optional<std::string> cobs_decode(const std::uint8_t *data, std::size_t len)
{
    std::string out;
    std::size_t i = 0;
    while (i < len) {
        const std::uint8_t code = data[i++];
        if (code == 0) {
            return std::nullopt;
        }
        for (std::uint8_t k = 1; k < code; ++k) {
            if (i >= len || data[i] == 0) {
                return std::nullopt;
            }
            out.push_back(static_cast<char>(data[i++]));
        }
        if (code != 0xFF && i < len) {
            out.push_back('\0');
        }
    }
    return out;
}

std::optional<std::string> encode_frame(const LinkFrame &f)
{
    if (f.payload.size() > kMaxPayload || f.robot_id < -1 || f.robot_id > 15 || f.team > 1) {
        return std::nullopt;
    }
    std::uint8_t p[kMaxPacket];
    p[0] = static_cast<std::uint8_t>(f.type);
    p[1] = static_cast<std::uint8_t>((f.team << 7) | (f.robot_id < 0 ? 0x40 : (f.robot_id & 0x0F)));
    p[2] = f.sequence;
    p[3] = static_cast<std::uint8_t>(f.payload.size());
    std::size_t n = kHeaderBytes;
    for (const auto b : f.payload) {
        p[n++] = b;
    }
    const std::uint16_t crc = crc16_ccitt(p, n);
    p[n++] = static_cast<std::uint8_t>(crc >> 8);
    p[n++] = static_cast<std::uint8_t>(crc & 0xFF);
    std::string out = cobs_encode(p, n);
    out.push_back('\0');
    return out;
}

void Decoder::reset()
{
    stats_.garbage_bytes += buf_.size();
    buf_.clear();
    overflow_ = false;
}

std::optional<LinkFrame> Decoder::push(std::uint8_t byte)
{
    if (byte != 0) {
        if (overflow_) {
            ++stats_.garbage_bytes;
            return std::nullopt;
        }
        buf_.push_back(static_cast<char>(byte));
        if (buf_.size() > kMaxEncoded) {
            ++stats_.oversize;
            stats_.garbage_bytes += buf_.size();
            buf_.clear();
            overflow_ = true;
        }
        return std::nullopt;
    }
    // delimiter
    if (overflow_) {
        overflow_ = false;
        return std::nullopt;
    }
    if (buf_.empty()) {
        return std::nullopt; // idle delimiters are allowed
    }
    const std::string raw = std::move(buf_);
    buf_.clear();
    auto drop = [&](std::uint64_t &reason) -> std::optional<LinkFrame> {
        ++reason;
        stats_.garbage_bytes += raw.size() + 1;
        return std::nullopt;
    };
    const auto packet = cobs_decode(reinterpret_cast<const std::uint8_t *>(raw.data()), raw.size());
    if (!packet) {
        return drop(stats_.bad_cobs);
    }
    const auto *p = reinterpret_cast<const std::uint8_t *>(packet->data());
    const std::size_t n = packet->size();
    if (n < kHeaderBytes + 2 || p[3] > kMaxPayload || n != kHeaderBytes + p[3] + 2u) {
        return drop(stats_.bad_length);
    }
    const std::uint16_t crc = static_cast<std::uint16_t>((p[n - 2] << 8) | p[n - 1]);
    if (crc16_ccitt(p, n - 2) != crc) {
        return drop(stats_.bad_crc);
    }
    const auto type = static_cast<FrameType>(p[0]);
    if (type != FrameType::ToRobot && type != FrameType::FromRobot && type != FrameType::Status) {
        return drop(stats_.bad_type);
    }
    LinkFrame f;
    f.type = type;
    f.team = static_cast<std::uint8_t>(p[1] >> 7);
    f.robot_id = (p[1] & 0x40) ? -1 : (p[1] & 0x0F);
    f.sequence = p[2];
    f.payload.assign(p + kHeaderBytes, p + kHeaderBytes + p[3]);
    ++stats_.frames;
    return f;
}

} // namespace skuba::radio_bridge
