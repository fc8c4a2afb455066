#include "interop/gc/tests/fake_peer.hpp"

#include <cstdio>

namespace skuba::gc::test {

std::string from_hex(const std::string &hex)
{
    std::string out;
    for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
        out.push_back(static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16)));
    }
    return out;
}

std::string to_hex(const std::string &bytes)
{
    std::string out;
    char b[3];
    for (const unsigned char c : bytes) {
        std::snprintf(b, sizeof b, "%02x", c);
        out += b;
    }
    return out;
}

FakePeer::FakePeer(std::vector<std::vector<Step>> scripts) : scripts_(std::move(scripts))
{
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    const int one = 1;
    ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(listen_fd_, reinterpret_cast<sockaddr *>(&a), sizeof a);
    ::listen(listen_fd_, 4);
    socklen_t len = sizeof a;
    ::getsockname(listen_fd_, reinterpret_cast<sockaddr *>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { run(); });
}

FakePeer::~FakePeer()
{
    ::shutdown(listen_fd_, SHUT_RDWR);
    if (thread_.joinable()) {
        thread_.join();
    }
    ::close(listen_fd_);
}

void FakePeer::run()
{
    for (const auto &script : scripts_) {
        pollfd p{listen_fd_, POLLIN, 0};
        if (::poll(&p, 1, 10000) <= 0) {
            std::lock_guard<std::mutex> lock(m_);
            ok_ = false;
            return;
        }
        const int c = ::accept(listen_fd_, nullptr, nullptr);
        if (c < 0) {
            std::lock_guard<std::mutex> lock(m_);
            ok_ = false;
            return;
        }
        std::string got;
        bool closed = false;
        for (const auto &s : script) {
            if (s.kind == Step::Send) {
                ::send(c, s.bytes.data(), s.bytes.size(), MSG_NOSIGNAL);
            } else if (s.kind == Step::Expect) {
                std::string chunk;
                while (chunk.size() < s.bytes.size()) {
                    pollfd q{c, POLLIN, 0};
                    if (::poll(&q, 1, 10000) <= 0) {
                        break;
                    }
                    char buf[4096];
                    const ssize_t n = ::recv(c, buf, std::min(sizeof buf, s.bytes.size() - chunk.size()), 0);
                    if (n <= 0) {
                        break;
                    }
                    chunk.append(buf, static_cast<std::size_t>(n));
                }
                got += chunk;
                if (chunk != s.bytes) {
                    std::lock_guard<std::mutex> lock(m_);
                    ok_ = false;
                }
            } else {
                ::close(c);
                closed = true;
                break;
            }
        }
        if (!closed) {
            // keep the connection until the client closes it
            char buf[256];
            pollfd q{c, POLLIN, 0};
            while (::poll(&q, 1, 2000) > 0 && ::recv(c, buf, sizeof buf, 0) > 0) {
            }
            ::close(c);
        }
        std::lock_guard<std::mutex> lock(m_);
        received_.push_back(got);
    }
}

std::vector<std::string> FakePeer::received()
{
    if (thread_.joinable()) {
        thread_.join();
    }
    std::lock_guard<std::mutex> lock(m_);
    return received_;
}

bool FakePeer::all_expectations_met()
{
    received();
    std::lock_guard<std::mutex> lock(m_);
    return ok_;
}

} // namespace skuba::gc::test
