// A TCP client with timeouts on every call, and a varint-delimited message connection on
// top of it (the game controller's autoref, team and CI protocols).
//
// Nothing here throws or raises SIGPIPE: a refused connection, a peer that closes, a
// timeout or bytes that do not frame leave the client closed (connected() false) with the
// reason in last_error() and the counters in stats(); the owner reconnects when it likes.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include <google/protobuf/message_lite.h>

#include "interop/gc/delimited.hpp"

namespace skuba::gc {

// Owns one file descriptor.
class Fd {
public:
    Fd() = default;
    explicit Fd(int fd) : fd_(fd) {}
    Fd(const Fd &) = delete;
    Fd &operator=(const Fd &) = delete;
    Fd(Fd &&o) noexcept : fd_(o.release()) {}
    Fd &operator=(Fd &&o) noexcept;
    ~Fd() { reset(); }

    int get() const { return fd_; }
    bool valid() const { return fd_ >= 0; }
    int release();
    void reset(int fd = -1);

private:
    int fd_ = -1;
};

class TcpClient {
public:
    enum class Recv { Data, Timeout, Closed };

    // Resolves host (name or dotted IPv4) and connects within timeout_ms.
    bool connect(const std::string &host, std::uint16_t port, int timeout_ms);
    bool connected() const { return fd_.valid(); }
    void close() { fd_.reset(); }
    // Sends every byte within timeout_ms; on failure closes and returns false.
    bool send_all(const std::string &bytes, int timeout_ms);
    // Waits up to timeout_ms for bytes and appends what arrived to out. Closed when the
    // peer closed or the socket failed (the client is then closed).
    Recv receive(std::string &out, int timeout_ms);
    const std::string &last_error() const { return error_; }

private:
    Fd fd_;
    std::string error_;
};

struct LinkStats {
    std::uint64_t connects = 0;
    std::uint64_t connect_failures = 0;
    std::uint64_t disconnects = 0; // peer closed, error, or unframeable bytes
    std::uint64_t frames_in = 0;
    std::uint64_t frames_out = 0;
    std::uint64_t undecodable = 0; // frames that are not the expected message (counted by owners)
    std::uint64_t oversize = 0;    // size prefixes above the limit
    std::uint64_t bad_prefix = 0;  // size prefixes longer than a varint may be
    std::uint64_t send_failures = 0;
};

// A TCP connection that carries varint-delimited protobuf messages.
class DelimitedConnection {
public:
    explicit DelimitedConnection(std::size_t max_frame_bytes = kMaxFrameBytes) : reader_(max_frame_bytes) {}

    bool connect(const std::string &host, std::uint16_t port, int timeout_ms);
    bool connected() const { return tcp_.connected(); }
    void close();
    bool send(const google::protobuf::MessageLite &msg, int timeout_ms);
    // Waits up to timeout_ms for bytes and calls on_frame for each complete frame's payload;
    // returns the number of frames. Closes the connection on peer close or bad framing.
    int poll(int timeout_ms, const std::function<void(const std::string &)> &on_frame);

    LinkStats &stats() { return stats_; }
    const LinkStats &stats() const { return stats_; }
    const std::string &last_error() const { return tcp_.last_error(); }

private:
    void drop(const char *why);

    TcpClient tcp_;
    DelimitedReader reader_;
    LinkStats stats_;
    std::string rx_;
    std::string why_;
};

} // namespace skuba::gc
