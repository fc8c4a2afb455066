// The serial framing between skuba-radio-bridge and a radio base station (both ways;
// byte map in docs/ssl_interop.md, "Radio bridge"):
//
//   on the wire:  COBS(packet) 0x00          (0x00 appears only as the frame delimiter)
//   packet:       type | address | sequence | length N | payload[N] | CRC-16 (big-endian)
//
// The CRC is CRC-16/CCITT-FALSE (firmware/common/crc16.h) over type..payload. The
// decoder takes any bytes: what does not frame is counted by reason and dropped, and
// it resynchronises at the next 0x00.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace skuba::radio_bridge {

inline constexpr std::size_t kMaxPayload = 64;
inline constexpr std::size_t kHeaderBytes = 4;
inline constexpr std::size_t kMaxPacket = kHeaderBytes + kMaxPayload + 2;
// COBS adds one byte per 254 (and one at the start): the longest frame without its delimiter.
inline constexpr std::size_t kMaxEncoded = kMaxPacket + kMaxPacket / 254 + 1;

enum class FrameType : std::uint8_t {
    ToRobot = 0x01,   // host -> base station: send these on-air bytes to the robot(s)
    FromRobot = 0x81, // base station -> host: on-air bytes received from a robot
    Status = 0x82,    // base station -> host: its own status (payload not interpreted)
};

// address: bit 7 team (0 blue, 1 yellow), bit 6 broadcast, bits 3..0 robot id.
struct LinkFrame {
    FrameType type = FrameType::ToRobot;
    std::uint8_t team = 0;     // 0 blue, 1 yellow (radio_frame_t numbering)
    int robot_id = 0;          // 0..15, -1 broadcast
    std::uint8_t sequence = 0; // low 8 bits of radio_frame_t.sequence
    std::vector<std::uint8_t> payload;
};

// Consistent-overhead byte stuffing; encode output contains no 0x00.
std::string cobs_encode(const std::uint8_t *data, std::size_t len);
// nullopt when the bytes are not a valid COBS encoding.
std::optional<std::string> cobs_decode(const std::uint8_t *data, std::size_t len);

// The bytes to write: COBS(packet) then 0x00. nullopt if the frame cannot be encoded
// (payload longer than kMaxPayload, robot id outside -1..15).
std::optional<std::string> encode_frame(const LinkFrame &f);

struct DecodeStats {
    std::uint64_t frames = 0;
    std::uint64_t garbage_bytes = 0; // bytes of frames that were dropped, for any reason
    std::uint64_t oversize = 0;      // no delimiter within kMaxEncoded bytes
    std::uint64_t bad_cobs = 0;
    std::uint64_t bad_length = 0; // packet shorter than a header or length field wrong
    std::uint64_t bad_crc = 0;
    std::uint64_t bad_type = 0;
};

class Decoder {
public:
    // Feeds bytes; calls out() for each valid frame.
    template <class F> void feed(const std::uint8_t *data, std::size_t len, F &&out)
    {
        for (std::size_t i = 0; i < len; ++i) {
            if (auto f = push(data[i])) {
                out(*f);
            }
        }
    }
    std::optional<LinkFrame> push(std::uint8_t byte);
    // Drops a partial frame (after the device was reopened).
    void reset();
    const DecodeStats &stats() const { return stats_; }

private:
    std::string buf_;
    bool overflow_ = false;
    DecodeStats stats_;
};

} // namespace skuba::radio_bridge
