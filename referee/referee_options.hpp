// Command-line options of skuba-referee (and of any program that embeds the referee):
// parsed into a RefereeConfig plus the LCM URL. A wrong option stops with a message
// naming it and its allowed range.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "referee/config.hpp"

namespace skuba::referee {

struct RefereeOptions {
    RefereeConfig config;
    std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
    std::string summary_path; // empty: no summary file
    bool quiet = false;
    bool help = false;
};

// Parses argv[1..]; on error returns nullopt and sets `error` to one line naming the
// option and the allowed values.
std::optional<RefereeOptions> parse_referee_options(const std::vector<std::string> &args, std::string &error);
std::string referee_usage();

} // namespace skuba::referee
