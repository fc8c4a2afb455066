// Parsing one datagram as a league message, silently: a datagram that is not a complete
// message (malformed, truncated, required fields missing) returns false, and nothing is
// logged (protobuf's own ParseFromArray logs each failure, which a flood of bad
// datagrams would turn into a flood of log lines).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include <google/protobuf/message_lite.h>

namespace skuba::interop {

inline bool parse_datagram(google::protobuf::MessageLite &msg, const std::uint8_t *data, std::size_t len)
{
    if (len > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        return false;
    }
    return msg.ParsePartialFromArray(data, static_cast<int>(len)) && msg.IsInitialized();
}

} // namespace skuba::interop
