#include "interop/vision_receiver.hpp"
#include "interop/parse.hpp"

#include <cmath>
#include <limits>

#include "common/channels.hpp"
#include "interop/ssl_geometry.hpp"
#include "ssl_vision_wrapper.pb.h"

namespace skuba::interop {

namespace {

skuba::vision_robot_t from_ssl(const SSL_DetectionRobot &r)
{
    skuba::vision_robot_t o{};
    o.confidence = r.confidence();
    o.robot_id = static_cast<std::int32_t>(std::min<std::uint32_t>(r.robot_id(), 0x7FFFFFFF));
    o.x = r.x();
    o.y = r.y();
    o.orientation = r.orientation();
    o.pixel_x = r.pixel_x();
    o.pixel_y = r.pixel_y();
    o.height = r.height();
    return o;
}

bool finite_frame(const SSL_DetectionFrame &f)
{
    return std::isfinite(f.t_capture()) && std::isfinite(f.t_sent()) && std::fabs(f.t_sent()) < 1e12;
}

bool finite(const SSL_DetectionBall &b)
{
    return std::isfinite(b.x()) && std::isfinite(b.y()) && std::isfinite(b.z());
}

bool finite(const SSL_DetectionRobot &r)
{
    return std::isfinite(r.x()) && std::isfinite(r.y()) && std::isfinite(r.orientation());
}

} // namespace

skuba::vision_detection_t from_ssl(const SSL_DetectionFrame &in)
{
    skuba::vision_detection_t m{};
    m.frame_number = static_cast<std::int32_t>(in.frame_number() & 0x7FFFFFFFu);
    m.t_capture = in.t_capture();
    m.t_sent = in.t_sent();
    m.utime = std::llround(in.t_sent() * 1e6);
    m.camera_id = static_cast<std::int32_t>(std::min<std::uint32_t>(in.camera_id(), 0x7FFFFFFF));
    // Detections without finite coordinates are left out.
    for (const SSL_DetectionBall &b : in.balls()) {
        if (!finite(b)) {
            continue;
        }
        skuba::vision_ball_t o{};
        o.confidence = b.confidence();
        o.area = static_cast<float>(b.area());
        o.x = b.x();
        o.y = b.y();
        o.z = b.z();
        o.pixel_x = b.pixel_x();
        o.pixel_y = b.pixel_y();
        m.balls.push_back(o);
    }
    for (const SSL_DetectionRobot &r : in.robots_yellow()) {
        if (finite(r)) {
            m.robots_yellow.push_back(from_ssl(r));
        }
    }
    for (const SSL_DetectionRobot &r : in.robots_blue()) {
        if (finite(r)) {
            m.robots_blue.push_back(from_ssl(r));
        }
    }
    // LCM arrays carry int16 lengths.
    constexpr std::size_t kMax = std::numeric_limits<std::int16_t>::max();
    m.balls.resize(std::min(m.balls.size(), kMax));
    m.robots_yellow.resize(std::min(m.robots_yellow.size(), kMax));
    m.robots_blue.resize(std::min(m.robots_blue.size(), kMax));
    m.n_balls = static_cast<std::int16_t>(m.balls.size());
    m.n_robots_yellow = static_cast<std::int16_t>(m.robots_yellow.size());
    m.n_robots_blue = static_cast<std::int16_t>(m.robots_blue.size());
    return m;
}

VisionReceiver::VisionReceiver(Bus &bus, std::size_t max_datagram_bytes)
    : bus_(bus), max_bytes_(max_datagram_bytes)
{
    buffer_.reserve(max_bytes_ + 1);
}

VisionReceiver::VisionReceiver(Bus &bus, const Endpoint &group, const MulticastInterface &iface,
                               std::size_t max_datagram_bytes)
    : VisionReceiver(bus, max_datagram_bytes)
{
    socket_.emplace(UdpSocket::multicast_receiver(group, iface));
}

void VisionReceiver::handle_datagram(const std::uint8_t *data, std::size_t len)
{
    ++stats_.received;
    if (len > max_bytes_) {
        ++stats_.oversize;
        return;
    }
    SSL_WrapperPacket p;
    // A field between 1 m and 100 m long and wide, or the packet is not believed.
    auto plausible = [](const SSL_GeometryFieldSize &f) {
        return f.field_length() >= 1000 && f.field_length() <= 100000 && f.field_width() >= 1000 &&
               f.field_width() <= 100000;
    };
    if (!parse_datagram(p, data, len) || (p.has_detection() && !finite_frame(p.detection())) ||
        (p.has_geometry() && !plausible(p.geometry().field()))) {
        ++stats_.undecodable;
        return;
    }
    ++stats_.accepted;
    if (p.has_geometry()) {
        geometry_ = from_ssl(p.geometry().field(), geometry_.value_or(FieldGeometry{}));
        ++geometries_;
        if (on_geometry_) {
            on_geometry_(*geometry_);
        }
    }
    if (p.has_detection()) {
        bus_.publish(channel::kVision, from_ssl(p.detection()));
        ++detections_;
    }
}

int VisionReceiver::poll()
{
    if (!socket_) {
        return 0;
    }
    int n = 0;
    while (const std::optional<Datagram> d = socket_->receive(buffer_)) {
        ++n;
        if (d->truncated) {
            ++stats_.received;
            ++stats_.oversize;
            continue;
        }
        handle_datagram(buffer_.data(), d->size);
    }
    return n;
}

} // namespace skuba::interop
