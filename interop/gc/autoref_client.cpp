#include "interop/gc/autoref_client.hpp"

#include <algorithm>
#include <thread>

#include "common/channels.hpp"

namespace skuba::gc {

AutorefClient::AutorefClient(AutorefOptions opt) : opt_(std::move(opt)), backoff_ms_(opt_.backoff_min_ms) {}

void AutorefClient::queue(const ssl_gc::GameEvent &event)
{
    if (queue_.size() >= opt_.max_queue) {
        queue_.pop_front();
        ++stats_.events_dropped;
    }
    queue_.push_back(event);
    ++stats_.events_queued;
}

void AutorefClient::fail(const std::string &why)
{
    reason_ = why;
    conn_.close();
    state_ = State::Disconnected;
    awaiting_reply_ = false;
    next_attempt_ = Clock::now() + std::chrono::milliseconds(backoff_ms_);
    backoff_ms_ = std::min(backoff_ms_ * 2, opt_.backoff_max_ms);
}

void AutorefClient::send_next()
{
    if (state_ != State::Registered || awaiting_reply_ || queue_.empty()) {
        return;
    }
    ssl_gc::AutoRefToController msg;
    *msg.mutable_game_event() = queue_.front();
    if (!conn_.send(msg, opt_.send_timeout_ms)) {
        fail("send: " + conn_.last_error());
        return;
    }
    ++stats_.events_sent;
    awaiting_reply_ = true;
}

void AutorefClient::on_frame(const std::string &payload)
{
    ssl_gc::ControllerToAutoRef msg;
    if (!msg.ParsePartialFromString(payload) || !msg.IsInitialized()) {
        ++conn_.stats().undecodable;
        return;
    }
    if (!msg.has_controller_reply()) {
        ++stats_.replies_unexpected;
        return;
    }
    const auto &reply = msg.controller_reply();
    switch (state_) {
    case State::AwaitingToken: {
        ssl_gc::AutoRefRegistration reg;
        reg.set_identifier(opt_.identifier);
        if (!conn_.send(reg, opt_.send_timeout_ms)) {
            fail("send registration: " + conn_.last_error());
            return;
        }
        state_ = State::AwaitingRegistration;
    } break;
    case State::AwaitingRegistration:
        if (reply.status_code() == ssl_gc::ControllerReply::OK) {
            state_ = State::Registered;
            ++stats_.registrations;
            backoff_ms_ = opt_.backoff_min_ms;
        } else {
            ++stats_.registrations_rejected;
            fail("registration rejected: " + reply.reason());
        }
        break;
    case State::Registered:
        if (!awaiting_reply_) {
            ++stats_.replies_unexpected;
            break;
        }
        awaiting_reply_ = false;
        if (!queue_.empty()) {
            queue_.pop_front();
        }
        if (reply.status_code() == ssl_gc::ControllerReply::OK) {
            ++stats_.events_accepted;
        } else {
            ++stats_.events_rejected;
            reason_ = reply.reason();
        }
        break;
    case State::Disconnected:
        break;
    }
}

void AutorefClient::step(int timeout_ms)
{
    const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
    do {
        if (state_ == State::Disconnected) {
            if (Clock::now() < next_attempt_) {
                // wait for the back-off, within this step's time
                std::this_thread::sleep_until(std::min(next_attempt_, deadline));
                if (Clock::now() < next_attempt_) {
                    return;
                }
            }
            if (!conn_.connect(opt_.host, opt_.port, opt_.connect_timeout_ms)) {
                fail(conn_.last_error());
                return;
            }
            state_ = State::AwaitingToken;
        }
        send_next();
        if (state_ == State::Disconnected) {
            return;
        }
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        conn_.poll(static_cast<int>(std::max<long long>(0, left)),
                   [this](const std::string &p) { on_frame(p); });
        if (!conn_.connected() && state_ != State::Disconnected) {
            fail("connection lost: " + conn_.last_error());
            return;
        }
        send_next();
    } while (Clock::now() < deadline);
}

AutorefBridge::AutorefBridge(Bus &bus, AutorefClient &client, TimeBase time) : client_(client), time_(time)
{
    bus.subscribe<skuba::game_event_t>(channel::kGameEvents,
                                       [this](const skuba::game_event_t &e) { on_event(e); });
}

void AutorefBridge::on_event(const skuba::game_event_t &e)
{
    ssl_gc::GameEvent g;
    if (!to_league(e, time_, g)) {
        ++unmappable_;
        return;
    }
    g.clear_origin(); // the controller ignores it from autorefs and names the autoref itself
    client_.queue(g);
}

} // namespace skuba::gc
