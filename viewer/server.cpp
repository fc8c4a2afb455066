#include "viewer/server.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <lcm/lcm-cpp.hpp>

#include "viewer/decode.hpp"
#include "viewer/json_writer.hpp"
#include "viewer/log_index.hpp"

namespace skuba::viewer {
namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kMaxCommandBytes = 256;
constexpr double kMinSpeed = 1.0 / 64.0;
constexpr double kMaxSpeed = 64.0;
constexpr int kMaxQueuedLive = 20000; // live messages waiting for the io thread

struct Message {
    std::string channel;
    std::string type;
    std::string json;
    std::int64_t utime = 0;
};

class WsSession;

// The state every connection shares (touched only by the io thread).
struct Hub {
    ServerOptions options;
    ServerStats stats;
    std::unique_ptr<LogIndex> log;              // log mode
    std::map<std::string, Message> live_latest; // live mode: latest per state key
    std::int64_t live_first_utime = -1;
    std::int64_t live_last_utime = 0;
    std::vector<std::weak_ptr<WsSession>> sessions;

    bool log_mode() const { return static_cast<bool>(log); }

    // Decodes one message; nullopt (and counted) when it is of no known type or bad.
    std::optional<Message> decode(const std::string &channel, const void *data, std::size_t len,
                                  std::int64_t utime)
    {
        ++stats.messages;
        Decoded d = decode_message(channel, data, len);
        if (!d.ok) {
            if (d.type.empty()) {
                ++stats.unknown_type;
            } else {
                ++stats.undecodable;
            }
            return std::nullopt;
        }
        return Message{channel, std::move(d.type), std::move(d.json), utime};
    }

    void stats_json(JsonWriter &w) const
    {
        w.begin_object();
        w.field("messages", static_cast<std::int64_t>(stats.messages));
        w.field("undecodable", static_cast<std::int64_t>(stats.undecodable));
        w.field("unknown_type", static_cast<std::int64_t>(stats.unknown_type));
        w.field("bad_commands", static_cast<std::int64_t>(stats.bad_commands));
        w.field("bad_http", static_cast<std::int64_t>(stats.bad_http));
        if (!log) {
            w.field("live_dropped", static_cast<std::int64_t>(stats.live_dropped));
        }
        if (log) {
            w.field("log_events", static_cast<std::int64_t>(log->size()));
            w.field("log_bad_regions", static_cast<std::int64_t>(log->bad_regions()));
            w.field("log_truncated", static_cast<std::int64_t>(log->truncated()));
            w.field("log_out_of_order", static_cast<std::int64_t>(log->out_of_order()));
            w.field("log_read_failures", static_cast<std::int64_t>(log->read_failures()));
        }
        w.end_object();
    }
};

bool parse_number(const std::string &text, double &out)
{
    if (text.empty() || text.size() > 32) {
        return false;
    }
    char *end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || !std::isfinite(v)) {
        return false;
    }
    out = v;
    return true;
}

// ---- WebSocket session: one page --------------------------------------------------------
class WsSession : public std::enable_shared_from_this<WsSession> {
public:
    WsSession(tcp::socket socket, Hub &hub) : ws_(std::move(socket)), hub_(hub), timer_(ws_.get_executor())
    {
        if (hub_.log_mode()) {
            t_ = hub_.log->first_utime();
            cursor_ = hub_.log->upper_bound(t_);
        }
    }

    void start(http::request<http::string_body> req)
    {
        beast::error_code ignored;
        beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true),
                                                         ignored); // small frames: no Nagle delay
        ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
        ws_.read_message_max(kMaxCommandBytes * 4);
        ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
    }

    // Live mode: a message for this page.
    void offer(const std::string &key, const Message &m) { pending_[key] = m; }

    void flush()
    {
        if (writing_ || closed_ || (!dirty_ && pending_.empty())) {
            return;
        }
        JsonWriter w;
        w.begin_object();
        w.field("type", "frame");
        w.field("reset", reset_);
        w.field("playing", playing_);
        w.field("speed", speed_);
        if (hub_.log_mode()) {
            w.field("mode", "log");
            w.field("t", 1e-6 * static_cast<double>(t_ - hub_.log->first_utime()));
            w.field("duration", 1e-6 * static_cast<double>(hub_.log->last_utime() - hub_.log->first_utime()));
            w.field("utime", t_);
        } else {
            w.field("mode", "live");
            const std::int64_t first = hub_.live_first_utime < 0 ? 0 : hub_.live_first_utime;
            w.field("t", 1e-6 * static_cast<double>(hub_.live_last_utime - first));
            w.field("utime", hub_.live_last_utime);
        }
        w.key("msgs").begin_array();
        for (const auto &[key, m] : pending_) {
            w.begin_object();
            w.field("key", key).field("ch", m.channel).field("type", m.type);
            w.field("utime", m.utime);
            w.key("d").raw(m.json);
            w.end_object();
        }
        w.end_array();
        w.key("stats");
        hub_.stats_json(w);
        w.end_object();
        pending_.clear();
        reset_ = false;
        dirty_ = false;
        send(w.take());
    }

    bool closed() const { return closed_; }

private:
    void send(std::string text)
    {
        out_ = std::move(text);
        writing_ = true;
        ws_.text(true);
        ws_.async_write(net::buffer(out_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
            self->writing_ = false;
            if (ec) {
                self->close();
                return;
            }
            self->flush();
        });
    }

    void on_accept(beast::error_code ec)
    {
        if (ec) {
            ++hub_.stats.bad_http;
            closed_ = true;
            return;
        }
        // First the hello with the geometry and the source, then the state at the start.
        JsonWriter w;
        w.begin_object();
        w.field("type", "hello");
        w.field("mode", hub_.log_mode() ? "log" : "live");
        w.field("source", hub_.log_mode() ? hub_.options.log_path : hub_.options.lcm_url);
        if (hub_.log_mode()) {
            w.field("duration", 1e-6 * static_cast<double>(hub_.log->last_utime() - hub_.log->first_utime()));
            w.field("first_utime", hub_.log->first_utime());
            w.field("tracks", hub_.log->truth_frames() ? "ground_truth" : "vision");
        }
        w.key("geometry").raw(geometry_json());
        w.end_object();
        hello_ = w.take();
        writing_ = true;
        ws_.text(true);
        ws_.async_write(net::buffer(hello_), [self = shared_from_this()](beast::error_code e, std::size_t) {
            self->writing_ = false;
            if (e) {
                self->close();
                return;
            }
            self->initial_state();
            self->read();
            self->tick();
        });
    }

    void initial_state()
    {
        reset_ = true;
        dirty_ = true;
        if (hub_.log_mode()) {
            load_state_at(t_);
        } else {
            for (const auto &[key, m] : hub_.live_latest) {
                pending_[key] = m;
            }
        }
        flush();
    }

    void read()
    {
        ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
            if (ec) {
                if (ec == websocket::error::message_too_big) {
                    ++self->hub_.stats.bad_commands;
                }
                self->close();
                return;
            }
            const bool text = self->ws_.got_text();
            std::string cmd = beast::buffers_to_string(self->in_.data());
            self->in_.consume(self->in_.size());
            if (!text || !self->command(cmd)) {
                ++self->hub_.stats.bad_commands;
                self->dirty_ = true;
            }
            self->flush();
            self->read();
        });
    }

    void tick()
    {
        if (closed_) {
            return;
        }
        const auto period = std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(hub_.options.flush_period_s));
        timer_.expires_after(period);
        timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
            if (ec || self->closed_) {
                return;
            }
            self->advance();
            self->flush();
            self->tick();
        });
    }

    // Log mode: plays on by the wall-clock time since the last tick times the speed.
    void advance()
    {
        const auto now = Clock::now();
        const double dt = std::chrono::duration<double>(now - last_tick_).count();
        last_tick_ = now;
        if (!hub_.log_mode() || !playing_) {
            return;
        }
        LogIndex &log = *hub_.log;
        carry_us_ += std::min(dt, 1.0) * speed_ * 1e6;
        const auto step = static_cast<std::int64_t>(carry_us_);
        carry_us_ -= static_cast<double>(step);
        std::int64_t t = t_ + step;
        if (t >= log.last_utime()) {
            t = log.last_utime();
            playing_ = false;
        }
        const std::size_t end = log.upper_bound(t);
        // Only the last event of each key in between is read and decoded.
        std::map<std::uint32_t, std::size_t> last;
        for (std::size_t i = cursor_; i < end; ++i) {
            last[log.entries()[i].key] = i;
        }
        std::vector<std::size_t> picks;
        for (const auto &kv : last) {
            picks.push_back(kv.second);
        }
        std::sort(picks.begin(), picks.end());
        for (std::size_t i : picks) {
            load_entry(i);
        }
        cursor_ = end;
        t_ = t;
        dirty_ = true;
    }

    void load_entry(std::size_t i)
    {
        LogIndex &log = *hub_.log;
        if (!log.read(i, event_)) {
            return;
        }
        if (auto m = hub_.decode(event_.channel, event_.data.data(), event_.data.size(), event_.utime)) {
            pending_[log.keys()[log.entries()[i].key]] = std::move(*m);
        }
    }

    void load_state_at(std::int64_t t)
    {
        pending_.clear();
        for (std::size_t i : hub_.log->latest_at(t)) {
            load_entry(i);
        }
    }

    void seek_to(std::int64_t t)
    {
        LogIndex &log = *hub_.log;
        t_ = std::clamp(t, log.first_utime(), log.last_utime());
        cursor_ = log.upper_bound(t_);
        carry_us_ = 0.0;
        load_state_at(t_);
        reset_ = true;
        dirty_ = true;
    }

    // "play", "pause", "speed X", "seek T" (s from the log's start), "step N" (frames).
    bool command(const std::string &text)
    {
        if (text.size() > kMaxCommandBytes) {
            return false;
        }
        std::istringstream in(text);
        std::string verb, arg, extra;
        in >> verb >> arg >> extra;
        if (!extra.empty()) {
            return false;
        }
        double v = 0.0;
        if (verb == "state" && arg.empty()) {
            dirty_ = true;
            return true;
        }
        if (!hub_.log_mode()) {
            return false; // live: nothing to control
        }
        LogIndex &log = *hub_.log;
        if (verb == "play" && arg.empty()) {
            if (t_ >= log.last_utime()) {
                seek_to(log.first_utime());
            }
            playing_ = true;
            last_tick_ = Clock::now();
        } else if (verb == "pause" && arg.empty()) {
            playing_ = false;
        } else if (verb == "speed" && parse_number(arg, v) && v >= kMinSpeed && v <= kMaxSpeed) {
            speed_ = v;
        } else if (verb == "seek" && parse_number(arg, v) && std::fabs(v) < 1e7) {
            seek_to(log.first_utime() + static_cast<std::int64_t>(std::llround(v * 1e6)));
        } else if (verb == "step" && parse_number(arg, v) && v == std::floor(v) && std::fabs(v) <= 1000) {
            playing_ = false;
            std::int64_t t = t_;
            const int n = static_cast<int>(v);
            for (int k = 0; k < std::abs(n); ++k) {
                const long i = n > 0 ? log.next_frame(t) : log.previous_frame(t);
                if (i < 0) {
                    break;
                }
                t = log.entries()[static_cast<std::size_t>(i)].utime;
            }
            seek_to(t);
        } else {
            return false;
        }
        dirty_ = true;
        return true;
    }

    void close()
    {
        closed_ = true;
        timer_.cancel();
    }

    websocket::stream<beast::tcp_stream> ws_;
    Hub &hub_;
    net::steady_timer timer_;
    beast::flat_buffer in_;
    std::string out_;
    std::string hello_;
    std::map<std::string, Message> pending_;
    LogEvent event_;
    bool writing_ = false;
    bool closed_ = false;
    bool reset_ = false;
    bool dirty_ = false;
    // log player
    bool playing_ = false;
    double speed_ = 1.0;
    std::int64_t t_ = 0;
    std::size_t cursor_ = 0;
    double carry_us_ = 0.0;
    Clock::time_point last_tick_ = Clock::now();
};

// ---- HTTP: the page's files, and the upgrade to WebSocket --------------------------------
std::string content_type(const std::string &path)
{
    auto ends = [&](const char *ext) {
        const std::string e(ext);
        return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
    };
    if (ends(".html"))
        return "text/html; charset=utf-8";
    if (ends(".js"))
        return "text/javascript; charset=utf-8";
    if (ends(".css"))
        return "text/css; charset=utf-8";
    if (ends(".png"))
        return "image/png";
    if (ends(".svg"))
        return "image/svg+xml";
    if (ends(".json"))
        return "application/json";
    return "";
}

bool safe_path(const std::string &p)
{
    if (p.empty() || p[0] != '/' || p.find("..") != std::string::npos || p.size() > 200) {
        return false;
    }
    for (char c : p) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                        c == '/' || c == '.' || c == '-' || c == '_';
        if (!ok) {
            return false;
        }
    }
    return true;
}

class HttpSession : public std::enable_shared_from_this<HttpSession> {
public:
    HttpSession(tcp::socket socket, Hub &hub) : stream_(std::move(socket)), hub_(hub) {}

    void start() { read(); }

private:
    void read()
    {
        req_ = {};
        parser_.emplace();
        parser_->header_limit(16 * 1024);
        parser_->body_limit(16 * 1024);
        stream_.expires_after(std::chrono::seconds(30));
        http::async_read(
            stream_, buffer_, *parser_,
            [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
    }

    void on_read(beast::error_code ec)
    {
        if (ec == http::error::end_of_stream) {
            beast::error_code ignored;
            stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
            return;
        }
        if (ec) {
            if (ec != beast::error::timeout && ec != net::error::operation_aborted) {
                ++hub_.stats.bad_http;
            }
            return;
        }
        req_ = parser_->release();
        if (websocket::is_upgrade(req_)) {
            stream_.expires_never();
            auto ws = std::make_shared<WsSession>(stream_.release_socket(), hub_);
            auto &list = hub_.sessions;
            list.erase(std::remove_if(list.begin(), list.end(), [](const auto &w) { return w.expired(); }),
                       list.end());
            list.push_back(ws);
            ws->start(std::move(req_));
            return;
        }
        respond();
    }

    void respond()
    {
        auto res = std::make_shared<http::response<http::string_body>>();
        res->version(req_.version());
        res->keep_alive(req_.keep_alive());
        res->set(http::field::server, "skuba-view");
        res->set(http::field::cache_control, "no-store");
        std::string target(req_.target());
        const auto q = target.find('?');
        if (q != std::string::npos) {
            target.resize(q);
        }
        if (target == "/") {
            target = "/index.html";
        }
        const std::string type = content_type(target);
        std::string body;
        bool found = false;
        if ((req_.method() == http::verb::get || req_.method() == http::verb::head) && safe_path(target) &&
            !type.empty()) {
            std::ifstream f(hub_.options.web_root + target, std::ios::binary);
            if (f) {
                std::ostringstream ss;
                ss << f.rdbuf();
                body = ss.str();
                found = true;
            }
        }
        if (!found) {
            ++hub_.stats.bad_http;
            res->result(http::status::not_found);
            res->set(http::field::content_type, "text/plain");
            res->body() = "not found\n";
        } else {
            res->result(http::status::ok);
            res->set(http::field::content_type, type);
            if (req_.method() != http::verb::head) {
                res->body() = std::move(body);
            }
        }
        res->prepare_payload();
        http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
            if (ec || !res->keep_alive()) {
                beast::error_code ignored;
                self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                return;
            }
            self->read();
        });
    }

    beast::tcp_stream stream_;
    Hub &hub_;
    beast::flat_buffer buffer_;
    std::optional<http::request_parser<http::string_body>> parser_;
    http::request<http::string_body> req_;
};

class Listener : public std::enable_shared_from_this<Listener> {
public:
    Listener(net::io_context &ioc, tcp::endpoint ep, Hub &hub) : acceptor_(ioc), hub_(hub)
    {
        acceptor_.open(ep.protocol());
        acceptor_.set_option(net::socket_base::reuse_address(true));
        acceptor_.bind(ep);
        acceptor_.listen(net::socket_base::max_listen_connections);
    }
    int port() const { return acceptor_.local_endpoint().port(); }
    void accept()
    {
        acceptor_.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket s) {
            if (!ec) {
                std::make_shared<HttpSession>(std::move(s), self->hub_)->start();
            }
            if (ec != net::error::operation_aborted) {
                self->accept();
            }
        });
    }
    void stop()
    {
        beast::error_code ignored;
        acceptor_.close(ignored);
    }

private:
    tcp::acceptor acceptor_;
    Hub &hub_;
};

// ---- live source: an LCM thread hands messages to the io thread --------------------------
class LiveSource {
public:
    LiveSource(net::io_context &ioc, Hub &hub) : ioc_(ioc), hub_(hub), lcm_(hub.options.lcm_url)
    {
        if (!lcm_.good()) {
            throw std::runtime_error("cannot open LCM at '" + hub.options.lcm_url +
                                     "' (udpm needs a multicast route: ip route add 224.0.0.0/4 dev lo)");
        }
        lcm_.subscribeFunction(".*", &LiveSource::on_message, this);
        thread_ = std::thread([this] {
            while (!stop_) {
                lcm_.handleTimeout(100);
            }
        });
    }
    ~LiveSource()
    {
        stop_ = true;
        if (thread_.joinable()) {
            thread_.join();
        }
    }

private:
    static void on_message(const lcm::ReceiveBuffer *rbuf, const std::string &channel, LiveSource *self)
    {
        if (self->queued_.load() >= kMaxQueuedLive) {
            self->dropped_.fetch_add(1);
            return;
        }
        self->queued_.fetch_add(1);
        std::string bytes(static_cast<const char *>(rbuf->data), rbuf->data_size);
        const std::int64_t utime = rbuf->recv_utime;
        net::post(self->ioc_,
                  [self, channel, bytes = std::move(bytes), utime] { self->deliver(channel, bytes, utime); });
    }

    void deliver(const std::string &channel, const std::string &bytes, std::int64_t recv_utime)
    {
        queued_.fetch_sub(1);
        hub_.stats.live_dropped = dropped_.load();
        auto m = hub_.decode(channel, bytes.data(), bytes.size(), recv_utime);
        if (!m) {
            return;
        }
        if (hub_.live_first_utime < 0) {
            hub_.live_first_utime = recv_utime;
        }
        hub_.live_last_utime = recv_utime;
        const std::string key = state_key(channel, bytes.data(), bytes.size());
        hub_.live_latest[key] = *m;
        auto &list = hub_.sessions;
        list.erase(std::remove_if(list.begin(), list.end(),
                                  [](const std::weak_ptr<WsSession> &w) {
                                      auto s = w.lock();
                                      return !s || s->closed();
                                  }),
                   list.end());
        for (auto &w : list) {
            if (auto s = w.lock()) {
                s->offer(key, *m);
            }
        }
    }

    net::io_context &ioc_;
    Hub &hub_;
    lcm::LCM lcm_;
    std::atomic<bool> stop_{false};
    std::atomic<int> queued_{0};
    std::atomic<std::uint64_t> dropped_{0};
    std::thread thread_;
};

} // namespace

int run_server(const ServerOptions &options)
{
    Hub hub;
    hub.options = options;
    if (!options.log_path.empty()) {
        hub.log = std::make_unique<LogIndex>(options.log_path);
        if (hub.log->empty()) {
            std::fprintf(stderr, "skuba-view: warning: no events in '%s'\n", options.log_path.c_str());
        }
    }
    net::io_context ioc{1};
    boost::system::error_code ec;
    const auto addr = net::ip::make_address(options.address, ec);
    if (ec) {
        throw std::runtime_error("--address '" + options.address + "' is not an IP address");
    }
    std::shared_ptr<Listener> listener;
    try {
        listener = std::make_shared<Listener>(
            ioc, tcp::endpoint(addr, static_cast<unsigned short>(options.port)), hub);
    } catch (const boost::system::system_error &e) {
        throw std::runtime_error("cannot listen on " + options.address + ":" + std::to_string(options.port) +
                                 ": " + e.code().message());
    }
    listener->accept();
    std::unique_ptr<LiveSource> live;
    if (!hub.log) {
        live = std::make_unique<LiveSource>(ioc, hub);
    }
    net::signal_set signals(ioc, SIGINT, SIGTERM);
    signals.async_wait([&](beast::error_code, int) {
        listener->stop();
        ioc.stop();
    });
    std::printf("skuba-view: serving http://%s:%d/ (%s)\n", options.address.c_str(), listener->port(),
                hub.log ? ("log " + options.log_path).c_str() : ("live " + options.lcm_url).c_str());
    if (hub.log && !options.quiet) {
        std::printf("skuba-view: %zu events, %.1f s, %zu channels; %llu bad regions skipped\n",
                    hub.log->size(),
                    1e-6 * static_cast<double>(hub.log->last_utime() - hub.log->first_utime()),
                    hub.log->keys().size(), static_cast<unsigned long long>(hub.log->bad_regions()));
    }
    std::fflush(stdout);
    ioc.run();
    live.reset();
    if (!options.quiet) {
        const auto &s = hub.stats;
        std::printf(
            "skuba-view: %llu messages, %llu undecodable, %llu of unknown type, %llu bad commands, "
            "%llu bad HTTP requests\n",
            static_cast<unsigned long long>(s.messages), static_cast<unsigned long long>(s.undecodable),
            static_cast<unsigned long long>(s.unknown_type), static_cast<unsigned long long>(s.bad_commands),
            static_cast<unsigned long long>(s.bad_http));
    }
    return 0;
}

} // namespace skuba::viewer
