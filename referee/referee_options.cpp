// WIP stub.
#include "referee/referee_options.hpp"

namespace skuba::referee {

std::optional<RefereeOptions> parse_referee_options(const std::vector<std::string> &, std::string &)
{
    return RefereeOptions{};
}

std::string referee_usage() { return "usage: skuba-referee [options]\n"; }

} // namespace skuba::referee
