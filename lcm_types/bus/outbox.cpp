#include "lcm_types/bus/outbox.hpp"

#include <algorithm>

#include "lcm_types/bus/bus.hpp"

namespace skuba {

void Outbox::publish_to(Bus &bus)
{
    std::size_t i = 0;
    try {
        for (; i < size_; ++i) {
            bus.publish_raw(entries_[i].channel, entries_[i].bytes.data(), entries_[i].bytes.size());
        }
    } catch (...) {
        // Keep what was not published, in order, at the front.
        std::rotate(entries_.begin(), entries_.begin() + static_cast<std::ptrdiff_t>(i + 1),
                    entries_.begin() + static_cast<std::ptrdiff_t>(size_));
        size_ -= i + 1;
        throw;
    }
    size_ = 0;
}

} // namespace skuba
