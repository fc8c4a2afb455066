#include "lcm_types/bus/bus.hpp"

#include <utility>

namespace skuba {

Bus::Bus(const std::string &url) : lcm_(url)
{
    if (!lcm_.good()) {
        throw std::runtime_error("cannot open LCM at '" + url +
                                 "' (udpm needs a multicast route: ip route add 224.0.0.0/4 dev lo)");
    }
}

void Bus::open_log(const std::string &path)
{
    auto log = std::make_unique<lcm::LogFile>(path, "w");
    if (!log->good()) {
        throw std::runtime_error("cannot write the LCM log '" + path + "'");
    }
    log_ = std::move(log);
}

void Bus::publish_raw(const std::string &channel, const void *data, size_t len)
{
    if (lcm_.publish(channel, data, static_cast<unsigned>(len)) != 0) {
        throw std::runtime_error("Bus: publishing on " + channel + " failed");
    }
    if (log_ && log_this(channel)) {
        lcm::LogEvent ev;
        ev.eventnum = static_cast<int64_t>(logged_);
        ev.timestamp = utime_;
        ev.channel = channel;
        ev.datalen = static_cast<int32_t>(len);
        ev.data = const_cast<void *>(data); // the C API takes a non-const pointer; it only reads
        if (log_->writeEvent(&ev) != 0) {
            throw std::runtime_error("Bus: writing the LCM log failed");
        }
        ++logged_;
    }
}

void Bus::set_log_every(const std::string &channel, unsigned every)
{
    log_every_[channel] = LogRate{every, 0};
}

bool Bus::log_this(const std::string &channel)
{
    const auto it = log_every_.find(channel);
    if (it == log_every_.end()) {
        return true;
    }
    LogRate &r = it->second;
    if (r.every == 0) {
        return false;
    }
    const bool take = r.seen % r.every == 0;
    ++r.seen;
    return take;
}

void Bus::subscribe_raw(const std::string &channel, std::function<void(const void *, size_t)> handler)
{
    handlers_.push_back(std::make_unique<Handler>(Handler{std::move(handler)}));
    lcm_.subscribeFunction(channel, &Bus::dispatch, handlers_.back().get());
}

void Bus::dispatch(const lcm::ReceiveBuffer *rbuf, const std::string &, Handler *h)
{
    h->fn(rbuf->data, rbuf->data_size);
}

int Bus::handle_ready()
{
    int n = 0;
    while (lcm_.handleTimeout(0) > 0) {
        ++n;
    }
    return n;
}

int Bus::handle_timeout(int timeout_ms) { return lcm_.handleTimeout(timeout_ms) > 0 ? 1 : 0; }

} // namespace skuba
