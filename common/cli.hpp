// Command-line values for every program: a bad value stops with a message naming the
// option and the allowed range (std::invalid_argument; the program prints it and exits 2).
#pragma once

#include <string>

#include "common/team.hpp"

namespace skuba::cli {

// A number in [lo, hi].
double number(const std::string &option, const std::string &value, double lo, double hi);
// A whole number in [lo, hi].
long long integer(const std::string &option, const std::string &value, long long lo, long long hi);
Team team(const std::string &option, const std::string &value);
Side side(const std::string &option, const std::string &value);

// Walks argv: `next_value()` returns the value of the current option or throws
// "OPTION needs a value".
class Args {
public:
    Args(int argc, const char *const *argv) : argc_(argc), argv_(argv) {}
    bool next(); // advances to the next argument; false at the end
    const std::string &option() const { return option_; }
    std::string value();               // the argument after the current option
    [[noreturn]] void unknown() const; // throws "unknown option 'X'"

private:
    int argc_;
    const char *const *argv_;
    int i_ = 0;
    std::string option_;
};

} // namespace skuba::cli
