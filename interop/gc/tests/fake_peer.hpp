// A scripted TCP peer for protocol tests: listens on 127.0.0.1 (any free port), accepts
// connections one after another and plays a script on each: send these bytes, expect
// exactly these bytes, or close. What it received is kept for the test to compare.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace skuba::gc::test {

std::string from_hex(const std::string &hex);
std::string to_hex(const std::string &bytes);

struct Step {
    enum Kind { Send, Expect, Close } kind;
    std::string bytes; // Send: what to send; Expect: how many bytes to read and compare
};

class FakePeer {
public:
    // One script per connection, in order.
    explicit FakePeer(std::vector<std::vector<Step>> scripts);
    ~FakePeer();
    std::uint16_t port() const { return port_; }
    // Everything received per connection (joined after the scripts finished).
    std::vector<std::string> received();
    bool all_expectations_met();

private:
    void run();
    int listen_fd_ = -1;
    std::uint16_t port_ = 0;
    std::vector<std::vector<Step>> scripts_;
    std::vector<std::string> received_;
    bool ok_ = true;
    std::mutex m_;
    std::thread thread_;
};

} // namespace skuba::gc::test
