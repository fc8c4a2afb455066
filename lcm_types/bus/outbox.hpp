// Messages held back for a Bus: what a producer publishes while it may not touch the bus
// (e.g. an AI frame computed on another thread), kept in the order added and published
// later in that order.
//
//   Outbox out;
//   out.add("SKUBA_RADIO_CMD_BLUE", frame);   // encoded now, into the outbox's own bytes
//   ...
//   out.publish_to(bus);                      // bus.publish_raw of each, in order; empties
//
// add() touches only the outbox (never the bus, its encode buffer or its LCM instance), so
// outboxes of different producers can be filled at the same time on different threads.
// Publishing an outbox gives the bus (its subscribers, its log) exactly the bytes and the
// order that publishing each message directly at add() would have, provided nothing
// else is published on that bus in between.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace skuba {

class Bus;

class Outbox {
public:
    template <class Msg> void add(const std::string &channel, const Msg &msg)
    {
        Entry &e = next_entry();
        const int len = msg.getEncodedSize();
        e.channel = channel;
        e.bytes.resize(static_cast<std::size_t>(len));
        if (msg.encode(e.bytes.data(), 0, len) != len) {
            --size_;
            throw std::runtime_error("Outbox: cannot encode a message for " + channel);
        }
    }

    // Publishes every held message on `bus` in the order added, then holds none. A
    // message whose publication throws is dropped with the ones before it; those after
    // it stay held.
    void publish_to(Bus &bus);

    std::size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    // The channel of the i-th held message (i < size()).
    const std::string &channel(std::size_t i) const { return entries_.at(i).channel; }
    void clear() { size_ = 0; }

private:
    struct Entry {
        std::string channel;
        std::vector<std::uint8_t> bytes;
    };
    // Entries are reused from one filling to the next (their strings and byte buffers keep
    // their capacity), so a steady producer allocates nothing.
    Entry &next_entry()
    {
        if (size_ == entries_.size()) {
            entries_.emplace_back();
        }
        return entries_[size_++];
    }

    std::vector<Entry> entries_;
    std::size_t size_ = 0;
};

} // namespace skuba
