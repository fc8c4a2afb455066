#include "interop/gc/udp_multicast.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace skuba::gc {

bool parse_host_port(const std::string &text, std::string &host, std::uint16_t &port, std::string &error)
{
    const auto colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
        error = "'" + text + "' is not HOST:PORT";
        return false;
    }
    const std::string p = text.substr(colon + 1);
    char *end = nullptr;
    const long v = std::strtol(p.c_str(), &end, 10);
    if (*end != '\0' || v < 1 || v > 65535) {
        error = "'" + p + "' is not a port in 1..65535";
        return false;
    }
    host = text.substr(0, colon);
    port = static_cast<std::uint16_t>(v);
    return true;
}

namespace {

bool to_addr(const std::string &text, in_addr &out, std::string &error, const char *what)
{
    if (::inet_pton(AF_INET, text.c_str(), &out) != 1) {
        error = std::string(what) + " '" + text + "' is not a dotted IPv4 address";
        return false;
    }
    return true;
}

} // namespace

MulticastSender::MulticastSender(const MulticastAddress &addr) : port_(addr.port)
{
    in_addr group{}, iface{};
    if (!to_addr(addr.group, group, error_, "group") ||
        !to_addr(addr.interface_address, iface, error_, "interface")) {
        return;
    }
    if (!IN_MULTICAST(ntohl(group.s_addr))) {
        error_ = "group '" + addr.group + "' is not a multicast address (224.0.0.0/4)";
        return;
    }
    if (addr.ttl < 0 || addr.ttl > 255) {
        error_ = "ttl " + std::to_string(addr.ttl) + " is outside 0..255";
        return;
    }
    Fd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
    const unsigned char ttl = static_cast<unsigned char>(addr.ttl);
    const unsigned char loop = addr.loopback ? 1 : 0;
    if (!fd.valid() || ::setsockopt(fd.get(), IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) != 0 ||
        ::setsockopt(fd.get(), IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) != 0 ||
        ::setsockopt(fd.get(), IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface) != 0) {
        error_ = std::string("multicast socket: ") + std::strerror(errno);
        return;
    }
    group_be_ = group.s_addr;
    fd_ = std::move(fd);
}

bool MulticastSender::send(const std::string &bytes)
{
    if (!ok()) {
        ++failures_;
        return false;
    }
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port_);
    to.sin_addr.s_addr = group_be_;
    const ssize_t n = ::sendto(fd_.get(), bytes.data(), bytes.size(), 0,
                               reinterpret_cast<const sockaddr *>(&to), sizeof to);
    if (n != static_cast<ssize_t>(bytes.size())) {
        ++failures_;
        return false;
    }
    ++sent_;
    return true;
}

MulticastReceiver::MulticastReceiver(const MulticastAddress &addr)
{
    in_addr group{}, iface{};
    if (!to_addr(addr.group, group, error_, "group") ||
        !to_addr(addr.interface_address, iface, error_, "interface")) {
        return;
    }
    Fd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
    const int one = 1;
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_port = htons(addr.port);
    local.sin_addr.s_addr = group.s_addr; // receive only this group's datagrams
    ip_mreq mreq{};
    mreq.imr_multiaddr = group;
    mreq.imr_interface = iface;
    if (!fd.valid() || ::setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
        ::bind(fd.get(), reinterpret_cast<const sockaddr *>(&local), sizeof local) != 0 ||
        ::setsockopt(fd.get(), IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
        error_ = "multicast receiver on " + addr.group + ":" + std::to_string(addr.port) + ": " +
                 std::strerror(errno);
        return;
    }
    fd_ = std::move(fd);
}

bool MulticastReceiver::receive(std::string &out, int timeout_ms)
{
    if (!ok()) {
        return false;
    }
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) {
        return false;
    }
    char buf[65536];
    const ssize_t n = ::recv(fd_.get(), buf, sizeof buf, 0);
    if (n < 0) {
        return false;
    }
    out.assign(buf, static_cast<std::size_t>(n));
    ++received_;
    return true;
}

} // namespace skuba::gc
