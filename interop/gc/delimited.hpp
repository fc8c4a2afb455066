// The league's length-delimited framing: each protobuf message is preceded by its size
// in bytes as an unsigned varint (protobuf's writeDelimitedTo / parseDelimitedFrom, the
// game controller's TCP protocols for autorefs, teams and CI).
//
//   std::string bytes = gc::delimit(msg);       // varint size + message
//   gc::DelimitedReader reader(kMaxFrameBytes);
//   reader.feed(data, n);                        // whatever arrived on the stream
//   std::string payload;
//   while (reader.next(payload) == gc::DelimitedReader::Result::Frame) { ...parse... }
//
// A size prefix longer than 10 bytes or larger than the limit poisons the stream: the
// reader reports Result::Error from then on (a byte stream cannot be resynchronised),
// counts it, and the owner drops the connection. It never throws on any input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <google/protobuf/message_lite.h>

namespace skuba::gc {

// Larger frames are refused (the controller's largest message, a CiOutput with a full
// Referee and its game events, is a few kB).
inline constexpr std::size_t kMaxFrameBytes = 1 << 20;

void append_varint(std::string &out, std::uint64_t value);
// Decodes a varint at data[0..len); returns the value and the bytes it used, or nullopt
// when more bytes are needed (need_more set) or the varint is longer than 10 bytes.
std::optional<std::uint64_t> parse_varint(const std::uint8_t *data, std::size_t len, std::size_t &used,
                                          bool &need_more);

// varint(size) followed by the serialised message.
std::string delimit(const google::protobuf::MessageLite &msg);
std::string delimit_bytes(const std::string &payload);

class DelimitedReader {
public:
    enum class Result { Frame, NeedMore, Error };

    explicit DelimitedReader(std::size_t max_frame_bytes = kMaxFrameBytes) : max_(max_frame_bytes) {}

    void feed(const void *data, std::size_t len);
    // The next complete frame's payload, NeedMore, or Error (stream unusable).
    Result next(std::string &payload);
    // Forget all buffered bytes and any error (after a reconnect).
    void reset();

    bool failed() const { return failed_; }
    std::uint64_t frames() const { return frames_; }
    std::uint64_t oversize() const { return oversize_; }
    std::uint64_t bad_prefix() const { return bad_prefix_; }
    std::size_t buffered() const { return buf_.size() - pos_; }

private:
    std::size_t max_;
    std::string buf_;
    std::size_t pos_ = 0;
    bool failed_ = false;
    std::uint64_t frames_ = 0;
    std::uint64_t oversize_ = 0;
    std::uint64_t bad_prefix_ = 0;
};

} // namespace skuba::gc
