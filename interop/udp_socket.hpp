// UDP sockets for the league's protocols: multicast senders and receivers with a chosen
// interface, unicast servers and clients. RAII: the socket closes with its object.
// Every receive is non-blocking and reports the datagram's full size, so a caller can
// drop (and count) what does not fit its limit.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <netinet/in.h>

namespace skuba::interop {

// An IPv4 address and port.
struct Endpoint {
    std::uint32_t address_be = 0; // network byte order
    std::uint16_t port = 0;       // host byte order

    static Endpoint from(const sockaddr_in &sa);
    sockaddr_in to_sockaddr() const;
    bool is_loopback() const; // 127.0.0.0/8
    std::string to_string() const;
    bool operator==(const Endpoint &o) const { return address_be == o.address_be && port == o.port; }
    bool operator!=(const Endpoint &o) const { return !(*this == o); }
};

// "a.b.c.d" or "localhost"; throws std::invalid_argument for anything else.
std::uint32_t parse_ipv4(const std::string &text);
// "host:port" with host as in parse_ipv4; throws std::invalid_argument.
Endpoint parse_endpoint(const std::string &text);

// Where multicast goes out and is joined: an interface name ("lo", "eth0") or one of its
// IPv4 addresses; empty = the kernel's choice.
struct MulticastInterface {
    std::string name_or_address = "lo";
};

struct Datagram {
    Endpoint from;
    std::size_t size = 0;   // the datagram's real size
    bool truncated = false; // larger than the buffer: only the buffer's bytes are there
};

class UdpSocket {
public:
    // Receives datagrams sent to group:port on the interface (SO_REUSEADDR, so several
    // programs on one host can listen to the same group).
    static UdpSocket multicast_receiver(const Endpoint &group, const MulticastInterface &iface);
    // Sends to a multicast group on the interface, with the TTL and loopback given.
    static UdpSocket multicast_sender(const MulticastInterface &iface, int ttl, bool loopback);
    // A server bound to address:port (address 0 = every interface); port 0 picks a free one.
    static UdpSocket bound(const Endpoint &local);

    UdpSocket(UdpSocket &&o) noexcept;
    UdpSocket &operator=(UdpSocket &&o) noexcept;
    UdpSocket(const UdpSocket &) = delete;
    UdpSocket &operator=(const UdpSocket &) = delete;
    ~UdpSocket();

    int fd() const { return fd_; }
    Endpoint local() const;

    // Sends one datagram; false when the kernel refuses it (counted by the caller).
    bool send_to(const void *data, std::size_t len, const Endpoint &to);
    // One waiting datagram into buf (resized to its capacity first), or nullopt if none.
    std::optional<Datagram> receive(std::vector<std::uint8_t> &buf);

private:
    explicit UdpSocket(int fd) : fd_(fd) {}
    int fd_ = -1;
};

// Waits until one of the sockets is readable or timeout_ms passes (0: just look).
// Returns true when something is readable.
bool wait_readable(const std::vector<int> &fds, int timeout_ms);

} // namespace skuba::interop
