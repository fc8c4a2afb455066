// An autoref's connection to an official ssl-game-controller (TCP, port 10007 by
// default, varint-delimited messages; docs/ssl_interop.md):
//
//   controller -> ControllerToAutoRef{controller_reply{next_token}}    on connect
//   autoref    -> AutoRefRegistration{identifier}                       (no signature)
//   controller -> ControllerToAutoRef{controller_reply{status_code}}   OK or REJECTED
//   autoref    -> AutoRefToController{game_event}    one at a time, each answered by
//   controller -> ControllerToAutoRef{controller_reply{status_code}}
//
// step() drives the exchange without blocking longer than its timeout: it reconnects
// with exponential back-off after any failure (refused, closed, rejected registration,
// bad framing), and events queued meanwhile are sent once registered (at least once: an
// event whose reply was lost with the connection is sent again).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <string>

#include "interop/gc/referee_map.hpp"
#include "interop/gc/tcp_client.hpp"
#include "lcm_types/bus/bus.hpp"
#include "ssl_gc_rcon_autoref.pb.h"

namespace skuba::gc {

struct AutorefOptions {
    std::string host = "127.0.0.1";
    std::uint16_t port = 10007;
    std::string identifier = "skuba-autoref";
    int connect_timeout_ms = 1000;
    int send_timeout_ms = 1000;
    int backoff_min_ms = 100;
    int backoff_max_ms = 5000;
    std::size_t max_queue = 1000; // older events are dropped (counted) beyond this
};

struct AutorefStats {
    std::uint64_t registrations = 0;
    std::uint64_t registrations_rejected = 0;
    std::uint64_t events_queued = 0;
    std::uint64_t events_sent = 0;
    std::uint64_t events_accepted = 0;
    std::uint64_t events_rejected = 0;
    std::uint64_t events_dropped = 0; // queue overflow
    std::uint64_t replies_unexpected = 0;
};

class AutorefClient {
public:
    enum class State { Disconnected, AwaitingToken, AwaitingRegistration, Registered };

    explicit AutorefClient(AutorefOptions opt);

    void queue(const ssl_gc::GameEvent &event);
    // Connects, registers, sends and reads replies for up to timeout_ms.
    void step(int timeout_ms);

    State state() const { return state_; }
    std::size_t pending() const { return queue_.size(); }
    const AutorefStats &stats() const { return stats_; }
    const LinkStats &link() const { return conn_.stats(); }
    const std::string &last_reason() const { return reason_; }

private:
    using Clock = std::chrono::steady_clock;
    void on_frame(const std::string &payload);
    void fail(const std::string &why);
    void send_next();

    AutorefOptions opt_;
    DelimitedConnection conn_;
    State state_ = State::Disconnected;
    std::deque<ssl_gc::GameEvent> queue_;
    bool awaiting_reply_ = false;
    int backoff_ms_;
    Clock::time_point next_attempt_{};
    AutorefStats stats_;
    std::string reason_;
};

// Feeds the client from LCM: every game_event_t on channel::kGameEvents (the project's
// auto-referee) is queued in the league's form; the caller keeps calling client.step().
class AutorefBridge {
public:
    AutorefBridge(Bus &bus, AutorefClient &client, TimeBase time = {});
    void on_event(const skuba::game_event_t &e);
    std::uint64_t unmappable() const { return unmappable_; }

private:
    AutorefClient &client_;
    TimeBase time_;
    std::uint64_t unmappable_ = 0;
};

} // namespace skuba::gc
