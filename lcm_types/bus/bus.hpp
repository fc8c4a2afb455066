// The project's LCM bus: one LCM instance plus an optional event log written in
// simulated time.
//
//   Bus bus("memq://");                   // in one process (deterministic)
//   Bus bus("udpm://239.255.76.67:7667?ttl=0");   // between processes on this host
//   bus.subscribe<skuba::vision_detection_t>("SKUBA_VISION", [&](const auto &m) {...});
//   bus.publish("SKUBA_RADIO_CMD_BLUE", frame);
//   bus.handle_ready();                    // dispatch what has arrived, never blocks
//
// With a log open, every message this bus publishes is also written to the log with the
// bus's current time (set_time, simulated microseconds in headless runs), so the same run
// gives the same log bit for bit, and lcm-logplayer replays it at simulated speed.
//
// memq:// is served by the bus itself, with the semantics of LCM's memq provider: a
// message nobody is subscribed to when it is published is dropped; the others are kept
// in the order published and handed, at handle_ready, to every subscription whose
// channel matches (the channel as a POSIX extended regular expression of the whole name,
// as LCM matches it) in the order subscribed, a subscription made during a message's
// dispatch not getting that message. (LCM's provider copies every message through
// malloc, a pipe, a mutex and a glib hash table: about 6 M instructions per simulated
// second of a match, docs/performance.md.) Every other URL goes to LCM. Like LCM's memq,
// the in-process queue is for one thread: the bus is not thread-safe in either case.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace skuba {

class Bus {
public:
    explicit Bus(const std::string &url);
    ~Bus();
    Bus(const Bus &) = delete;
    Bus &operator=(const Bus &) = delete;

    // Time stamped on logged events, microseconds.
    void set_time(int64_t utime) { utime_ = utime; }
    int64_t time() const { return utime_; }

    // Starts writing every published message to an LCM event log at `path`.
    void open_log(const std::string &path);
    uint64_t logged_events() const { return logged_; }
    // Logs only every `every`-th message published on `channel` (the first, then every
    // n-th); 0 logs none of them. Every other channel is logged in full.
    void set_log_every(const std::string &channel, unsigned every);

    void publish_raw(const std::string &channel, const void *data, size_t len);

    template <class Msg> void publish(const std::string &channel, const Msg &msg)
    {
        const int len = msg.getEncodedSize();
        buffer_.resize(static_cast<size_t>(len));
        if (msg.encode(buffer_.data(), 0, len) != len) {
            throw std::runtime_error("Bus: cannot encode a message for " + channel);
        }
        publish_raw(channel, buffer_.data(), buffer_.size());
    }

    // Calls handler for every message of type Msg on `channel`; undecodable messages
    // (including those whose decoding throws) are counted (undecodable()) and dropped.
    //
    // Each subscription decodes into a message of its own, kept from one message to the
    // next so that its arrays keep their capacity (no allocation per message once they
    // have grown). It is emptied first by assigning an empty message: the generated
    // decoders set every field except an array whose length field is zero, which they
    // leave as it was, so the handler sees what a fresh message would hold. A message
    // dispatched while the handler runs (a nested handle_ready) gets a fresh one.
    template <class Msg> void subscribe(const std::string &channel, std::function<void(const Msg &)> handler)
    {
        subscribe_raw(channel, [this, handler = std::move(handler), kept = Msg{},
                                busy = false](const void *data, size_t len) mutable {
            if (busy) {
                Msg fresh{};
                decode_and_handle(fresh, data, len, handler);
                return;
            }
            struct Busy {
                bool &flag;
                explicit Busy(bool &f) : flag(f) { flag = true; }
                ~Busy() { flag = false; }
                Busy(const Busy &) = delete;
                Busy &operator=(const Busy &) = delete;
            } const in_use(busy);
            kept = empty_message<Msg>();
            decode_and_handle(kept, data, len, handler);
        });
    }

    void subscribe_raw(const std::string &channel, std::function<void(const void *, size_t)> handler);

    // Dispatches every message that has already arrived; returns how many. Never blocks.
    int handle_ready();
    // Waits up to timeout_ms for a message and dispatches it; returns 0 on timeout.
    int handle_timeout(int timeout_ms);

    uint64_t undecodable() const { return undecodable_; }

private:
    template <class Msg> static const Msg &empty_message()
    {
        static const Msg empty{};
        return empty;
    }
    template <class Msg>
    void decode_and_handle(Msg &msg, const void *data, size_t len,
                           const std::function<void(const Msg &)> &handler)
    {
        try {
            // The generated decoders return -1 on hostile lengths (lcm_types/
            // harden_cpp.py); an exception (memory exhausted) is counted the same.
            if (msg.decode(data, 0, static_cast<int>(len)) < 0) {
                ++undecodable_;
                return;
            }
        } catch (const std::exception &) {
            ++undecodable_;
            return;
        }
        handler(msg);
    }

    struct Handler {
        std::function<void(const void *, size_t)> fn;
    };
    struct LogRate {
        unsigned every;
        std::uint64_t seen;
    };
    bool log_this(const std::string &channel);
    static void dispatch(const lcm::ReceiveBuffer *rbuf, const std::string &channel, Handler *h);

    // memq:// (lcm_ null): the subscriptions, which of them match each channel name seen
    // so far (in subscription order; kept up to date as subscriptions are added), the
    // queue, and queued messages' buffers kept for reuse.
    struct Subscription;
    struct Queued {
        std::vector<Handler *> *handlers = nullptr; // the channel's matching subscriptions
        std::vector<uint8_t> bytes;
    };
    std::vector<Handler *> &matching(const std::string &channel);
    void dispatch_next(); // the queue's first message to its subscriptions
    std::vector<std::unique_ptr<Subscription>> subscriptions_;
    std::unordered_map<std::string, std::vector<Handler *>> matching_;
    std::deque<std::unique_ptr<Queued>> queue_;
    std::vector<std::unique_ptr<Queued>> spare_;

    std::unique_ptr<lcm::LCM> lcm_;
    std::unique_ptr<lcm::LogFile> log_;
    std::map<std::string, LogRate> log_every_;
    std::vector<std::unique_ptr<Handler>> handlers_;
    std::vector<uint8_t> buffer_;
    int64_t utime_ = 0;
    uint64_t logged_ = 0;
    uint64_t undecodable_ = 0;
};

} // namespace skuba
