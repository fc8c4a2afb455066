// skuba-view's server: HTTP for the page's files, WebSocket for the stream (docs/viewer.md).
// One thread runs every connection, timer and log player; the live source's LCM thread only
// hands decoded messages over to it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/channels.hpp"

namespace skuba::viewer {

struct ServerOptions {
    std::string address = "127.0.0.1";
    int port = 8765;      // 0: any free port (printed on start)
    std::string web_root; // the page's files
    std::string log_path; // replay this log; empty: live from lcm_url
    std::string lcm_url = channel::kDefaultUrl;
    double flush_period_s = 0.02; // frames to the page at most this often
    bool quiet = false;
};

// What the server counted and dropped (also sent to the page in every frame's "stats").
struct ServerStats {
    std::uint64_t messages = 0;        // LCM messages read (log) or received (live)
    std::uint64_t undecodable = 0;     // a known type whose bytes did not decode
    std::uint64_t unknown_type = 0;    // a fingerprint of no known type
    std::uint64_t bad_commands = 0;    // WebSocket messages that are not a command
    std::uint64_t bad_http = 0;        // HTTP requests refused
    std::uint64_t log_bad_regions = 0; // bytes in the log skipped to the next event
    std::uint64_t log_truncated = 0;   // an event cut short at the end of the log
    std::uint64_t live_dropped = 0;    // live messages dropped as the page's thread fell behind
};

// Runs until SIGINT or SIGTERM; returns the exit code. Throws std::runtime_error when the log
// cannot be read or the address cannot be bound.
int run_server(const ServerOptions &options);

} // namespace skuba::viewer
