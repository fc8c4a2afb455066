#include "interop/udp_socket.hpp"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <poll.h>
#include <stdexcept>
#include <sys/socket.h>
#include <unistd.h>

namespace skuba::interop {

namespace {

[[noreturn]] void fail(const std::string &what)
{
    throw std::runtime_error(what + ": " + std::strerror(errno));
}

int new_socket()
{
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) {
        fail("socket");
    }
    return fd;
}

// ip_mreqn for an interface given by name or address.
ip_mreqn interface_request(const MulticastInterface &iface)
{
    ip_mreqn r{};
    const std::string &s = iface.name_or_address;
    if (s.empty()) {
        return r;
    }
    in_addr a{};
    if (::inet_pton(AF_INET, s.c_str(), &a) == 1) {
        r.imr_address = a;
        return r;
    }
    const unsigned index = ::if_nametoindex(s.c_str());
    if (index == 0) {
        throw std::invalid_argument("no network interface named '" + s + "'");
    }
    r.imr_ifindex = static_cast<int>(index);
    return r;
}

} // namespace

Endpoint Endpoint::from(const sockaddr_in &sa) { return Endpoint{sa.sin_addr.s_addr, ntohs(sa.sin_port)}; }

sockaddr_in Endpoint::to_sockaddr() const
{
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = address_be;
    sa.sin_port = htons(port);
    return sa;
}

bool Endpoint::is_loopback() const { return (ntohl(address_be) >> 24) == 127; }

std::string Endpoint::to_string() const
{
    char text[INET_ADDRSTRLEN] = {};
    in_addr a{};
    a.s_addr = address_be;
    ::inet_ntop(AF_INET, &a, text, sizeof text);
    return std::string(text) + ":" + std::to_string(port);
}

std::uint32_t parse_ipv4(const std::string &text)
{
    if (text == "localhost") {
        return htonl(INADDR_LOOPBACK);
    }
    in_addr a{};
    if (::inet_pton(AF_INET, text.c_str(), &a) != 1) {
        throw std::invalid_argument("'" + text + "' is not an IPv4 address");
    }
    return a.s_addr;
}

Endpoint parse_endpoint(const std::string &text)
{
    const auto colon = text.rfind(':');
    if (colon == std::string::npos) {
        throw std::invalid_argument("'" + text + "' is not host:port");
    }
    const std::string port = text.substr(colon + 1);
    char *end = nullptr;
    const long p = std::strtol(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || p < 0 || p > 65535) {
        throw std::invalid_argument("'" + port + "' is not a port number");
    }
    return Endpoint{parse_ipv4(text.substr(0, colon)), static_cast<std::uint16_t>(p)};
}

UdpSocket UdpSocket::multicast_receiver(const Endpoint &group, const MulticastInterface &iface)
{
    UdpSocket s(new_socket());
    const int one = 1;
    if (::setsockopt(s.fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) < 0) {
        fail("SO_REUSEADDR");
    }
    // Bound to the group's address: only this group's datagrams arrive here.
    const sockaddr_in sa = group.to_sockaddr();
    if (::bind(s.fd_, reinterpret_cast<const sockaddr *>(&sa), sizeof sa) < 0) {
        fail("bind " + group.to_string());
    }
    ip_mreqn m = interface_request(iface);
    m.imr_multiaddr.s_addr = group.address_be;
    if (::setsockopt(s.fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) < 0) {
        fail("joining " + group.to_string() + " on '" + iface.name_or_address + "'");
    }
    return s;
}

UdpSocket UdpSocket::multicast_sender(const MulticastInterface &iface, int ttl, bool loopback)
{
    UdpSocket s(new_socket());
    const ip_mreqn m = interface_request(iface);
    if (!iface.name_or_address.empty() &&
        ::setsockopt(s.fd_, IPPROTO_IP, IP_MULTICAST_IF, &m, sizeof m) < 0) {
        fail("IP_MULTICAST_IF '" + iface.name_or_address + "'");
    }
    const unsigned char t = static_cast<unsigned char>(ttl < 0 ? 0 : ttl > 255 ? 255 : ttl);
    if (::setsockopt(s.fd_, IPPROTO_IP, IP_MULTICAST_TTL, &t, sizeof t) < 0) {
        fail("IP_MULTICAST_TTL");
    }
    const unsigned char loop = loopback ? 1 : 0;
    if (::setsockopt(s.fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) < 0) {
        fail("IP_MULTICAST_LOOP");
    }
    return s;
}

UdpSocket UdpSocket::bound(const Endpoint &local)
{
    UdpSocket s(new_socket());
    const sockaddr_in sa = local.to_sockaddr();
    if (::bind(s.fd_, reinterpret_cast<const sockaddr *>(&sa), sizeof sa) < 0) {
        fail("bind " + local.to_string());
    }
    return s;
}

UdpSocket::UdpSocket(UdpSocket &&o) noexcept : fd_(o.fd_) { o.fd_ = -1; }

UdpSocket &UdpSocket::operator=(UdpSocket &&o) noexcept
{
    if (this != &o) {
        if (fd_ >= 0) {
            ::close(fd_);
        }
        fd_ = o.fd_;
        o.fd_ = -1;
    }
    return *this;
}

UdpSocket::~UdpSocket()
{
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

Endpoint UdpSocket::local() const
{
    sockaddr_in sa{};
    socklen_t len = sizeof sa;
    ::getsockname(fd_, reinterpret_cast<sockaddr *>(&sa), &len);
    return Endpoint::from(sa);
}

bool UdpSocket::send_to(const void *data, std::size_t len, const Endpoint &to)
{
    const sockaddr_in sa = to.to_sockaddr();
    const ssize_t n =
        ::sendto(fd_, data, len, MSG_NOSIGNAL, reinterpret_cast<const sockaddr *>(&sa), sizeof sa);
    return n == static_cast<ssize_t>(len);
}

std::optional<Datagram> UdpSocket::receive(std::vector<std::uint8_t> &buf)
{
    if (buf.size() < buf.capacity()) {
        buf.resize(buf.capacity());
    }
    sockaddr_in sa{};
    iovec iov{buf.data(), buf.size()};
    msghdr msg{};
    msg.msg_name = &sa;
    msg.msg_namelen = sizeof sa;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    // MSG_TRUNC: the return value is the datagram's real length.
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_TRUNC | MSG_DONTWAIT);
    if (n < 0) {
        return std::nullopt; // EAGAIN, or an ICMP error of an earlier send: nothing to read
    }
    Datagram d;
    d.from = Endpoint::from(sa);
    d.size = static_cast<std::size_t>(n);
    d.truncated = (msg.msg_flags & MSG_TRUNC) != 0 || d.size > buf.size();
    return d;
}

bool wait_readable(const std::vector<int> &fds, int timeout_ms)
{
    std::vector<pollfd> p;
    p.reserve(fds.size());
    for (int fd : fds) {
        p.push_back(pollfd{fd, POLLIN, 0});
    }
    if (p.empty()) {
        return false;
    }
    const int n = ::poll(p.data(), p.size(), timeout_ms);
    return n > 0;
}

} // namespace skuba::interop
