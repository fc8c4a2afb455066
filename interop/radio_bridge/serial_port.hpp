// A serial device (USB CDC base station, or a pseudo-terminal in tests) in raw mode.
#pragma once

#include <cstdint>
#include <string>

#include "interop/gc/tcp_client.hpp"

namespace skuba::radio_bridge {

// true if baud is one termios knows (9600 .. 4000000).
bool baud_supported(int baud);

class SerialPort {
public:
    enum class Read { Data, Timeout, Gone };

    // Opens path raw, 8N1, no flow control, at baud; false with error() otherwise.
    bool open(const std::string &path, int baud);
    bool is_open() const { return fd_.valid(); }
    void close() { fd_.reset(); }
    // Writes every byte (waiting up to timeout_ms); false (and closed) if the device failed.
    bool write_all(const std::string &bytes, int timeout_ms);
    // Waits up to timeout_ms; appends what arrived. Gone when the device disappeared (closed).
    Read read(std::string &out, int timeout_ms);
    const std::string &error() const { return error_; }

private:
    gc::Fd fd_;
    std::string error_;
};

} // namespace skuba::radio_bridge
