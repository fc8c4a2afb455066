// SSL-Vision multicast (a real field, grSim, the ER-Force simulator, skuba-sim --ssl)
// -> the project's LCM vision (docs/ssl_interop.md):
//   SSL_WrapperPacket.detection -> vision_detection_t on channel::kVision (mm and rad on
//       both sides; utime = t_sent in us)
//   SSL_WrapperPacket.geometry  -> FieldGeometry (mm -> m), kept in geometry()
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "common/field_geometry.hpp"
#include "interop/datagram_stats.hpp"
#include "interop/udp_socket.hpp"
#include "lcm_types/bus/bus.hpp"
#include "skuba/vision_detection_t.hpp"
#include "ssl_vision_detection.pb.h"

namespace skuba::interop {

// SSL_DetectionFrame -> vision_detection_t (same units).
skuba::vision_detection_t from_ssl(const SSL_DetectionFrame &in);

class VisionReceiver {
public:
    // Without a socket: feed handle_datagram() (tests).
    explicit VisionReceiver(Bus &bus, std::size_t max_datagram_bytes = 65507);
    // Joins `group` on the interface.
    VisionReceiver(Bus &bus, const Endpoint &group, const MulticastInterface &iface,
                   std::size_t max_datagram_bytes = 65507);

    void handle_datagram(const std::uint8_t *data, std::size_t len);
    // Reads every waiting datagram; returns how many.
    int poll();
    int fd() const { return socket_ ? socket_->fd() : -1; }

    // The field from the latest geometry packet, if one came.
    const std::optional<FieldGeometry> &geometry() const { return geometry_; }
    // Called with each new geometry (also when it equals the previous one).
    void on_geometry(std::function<void(const FieldGeometry &)> f) { on_geometry_ = std::move(f); }

    const DatagramStats &stats() const { return stats_; }
    std::uint64_t detections() const { return detections_; }
    std::uint64_t geometry_packets() const { return geometries_; }

private:
    Bus &bus_;
    std::optional<UdpSocket> socket_;
    std::size_t max_bytes_;
    std::vector<std::uint8_t> buffer_;
    std::optional<FieldGeometry> geometry_;
    std::function<void(const FieldGeometry &)> on_geometry_;
    DatagramStats stats_;
    std::uint64_t detections_ = 0;
    std::uint64_t geometries_ = 0;
};

} // namespace skuba::interop
