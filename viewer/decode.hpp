// Decodes the project's LCM messages (by their fingerprint, whatever the channel) into the
// JSON the page draws (docs/viewer.md lists the shapes).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace skuba::viewer {

struct Decoded {
    bool ok = false;
    std::string type; // LCM type name without the package, e.g. "ground_truth_t"
    std::string json; // the message as a JSON object
};

// Never throws. ok = false when the bytes do not decode; type is then the type their
// fingerprint names, or empty for a fingerprint of no known type.
Decoded decode_message(const std::string &channel, const void *data, std::size_t len);

// The key under which the page keeps a message's latest state: the channel, and for
// vision frames the channel and camera ("SKUBA_VISION#1"): each camera has its own state.
std::string state_key(const std::string &channel, const void *data, std::size_t len);

// The field geometry the page draws (common/field_geometry.hpp defaults) as JSON.
std::string geometry_json();

} // namespace skuba::viewer
