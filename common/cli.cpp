#include "common/cli.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace skuba::cli {

namespace {

std::string range(double lo, double hi)
{
    char buf[96];
    std::snprintf(buf, sizeof buf, "[%g, %g]", lo, hi);
    return buf;
}

} // namespace

double number(const std::string &option, const std::string &value, double lo, double hi)
{
    char *end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (value.empty() || end == value.c_str() || *end != '\0' || !(x >= lo && x <= hi)) {
        throw std::invalid_argument(option + ": '" + value + "' is not a number in " + range(lo, hi));
    }
    return x;
}

long long integer(const std::string &option, const std::string &value, long long lo, long long hi)
{
    char *end = nullptr;
    const long long x = std::strtoll(value.c_str(), &end, 10);
    if (value.empty() || end == value.c_str() || *end != '\0' || x < lo || x > hi) {
        throw std::invalid_argument(option + ": '" + value + "' is not a whole number in [" +
                                    std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return x;
}

Team team(const std::string &option, const std::string &value)
{
    if (const auto t = parse_team(value)) {
        return *t;
    }
    throw std::invalid_argument(option + ": '" + value + "' is neither blue nor yellow");
}

Side side(const std::string &option, const std::string &value)
{
    if (const auto s = parse_side(value)) {
        return *s;
    }
    throw std::invalid_argument(option + ": '" + value + "' is neither left nor right");
}

bool Args::next()
{
    if (++i_ >= argc_) {
        return false;
    }
    option_ = argv_[i_];
    return true;
}

std::string Args::value()
{
    if (i_ + 1 >= argc_) {
        throw std::invalid_argument(option_ + " needs a value");
    }
    return argv_[++i_];
}

void Args::unknown() const { throw std::invalid_argument("unknown option '" + option_ + "'"); }

} // namespace skuba::cli
