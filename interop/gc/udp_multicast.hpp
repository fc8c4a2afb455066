// UDP multicast for the league's datagram interfaces (Referee on 224.5.23.1:10003).
// Defaults keep traffic on this host: TTL 0, loopback on, the loopback interface.
#pragma once

#include <cstdint>
#include <string>

#include "interop/gc/tcp_client.hpp"

namespace skuba::gc {

struct MulticastAddress {
    std::string group = "224.5.23.1";
    std::uint16_t port = 10003;
    // IPv4 address of the interface to send on and join on ("127.0.0.1": loopback)
    std::string interface_address = "127.0.0.1";
    int ttl = 0;
    bool loopback = true;
};

// Parses "A.B.C.D:PORT" into address (group and port); false with a message otherwise.
bool parse_host_port(const std::string &text, std::string &host, std::uint16_t &port, std::string &error);

class MulticastSender {
public:
    // Opens the socket; ok() false and error() set when the address is unusable.
    explicit MulticastSender(const MulticastAddress &addr);
    bool ok() const { return fd_.valid(); }
    const std::string &error() const { return error_; }
    bool send(const std::string &bytes);
    std::uint64_t sent() const { return sent_; }
    std::uint64_t failures() const { return failures_; }

private:
    Fd fd_;
    std::string error_;
    std::uint32_t group_be_ = 0;
    std::uint16_t port_ = 0;
    std::uint64_t sent_ = 0;
    std::uint64_t failures_ = 0;
};

class MulticastReceiver {
public:
    explicit MulticastReceiver(const MulticastAddress &addr);
    bool ok() const { return fd_.valid(); }
    const std::string &error() const { return error_; }
    // Waits up to timeout_ms for one datagram; false on timeout.
    bool receive(std::string &out, int timeout_ms);
    std::uint64_t received() const { return received_; }

private:
    Fd fd_;
    std::string error_;
    std::uint64_t received_ = 0;
};

} // namespace skuba::gc
