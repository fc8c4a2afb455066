// What a receiver or server did with the datagrams it got, for the programs' statistics.
#pragma once

#include <cstdint>
#include <string>

namespace skuba::interop {

struct DatagramStats {
    std::uint64_t received = 0;    // datagrams read from the socket
    std::uint64_t accepted = 0;    // decoded and used
    std::uint64_t oversize = 0;    // larger than the receiver's limit: dropped unread
    std::uint64_t undecodable = 0; // not a valid message (malformed, truncated, missing fields)
    std::uint64_t refused = 0;     // from a source the options do not allow
    std::uint64_t sent = 0;        // datagrams sent (answers, packets)
    std::uint64_t send_failed = 0; // refused by the kernel

    // "received 10, accepted 9, oversize 0, undecodable 1, refused 0, sent 9, send failed 0"
    std::string to_string() const
    {
        return "received " + std::to_string(received) + ", accepted " + std::to_string(accepted) +
               ", oversize " + std::to_string(oversize) + ", undecodable " + std::to_string(undecodable) +
               ", refused " + std::to_string(refused) + ", sent " + std::to_string(sent) + ", send failed " +
               std::to_string(send_failed);
    }
};

} // namespace skuba::interop
