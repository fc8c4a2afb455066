// exp(-h / tau) of a first-order system, kept for the last two interval lengths.
#pragma once

#include <array>
#include <cmath>
#include <limits>

namespace skuba::sim {

// The physics steps of 600 a second in whole microseconds are 1666 and 1667 us in turn,
// so a motor's or a fuse's decay over a step nearly always repeats one of the last two.
// A miss computes the same quotient and the same exp as without the cache, so every
// result has the same bits. An entry starts as NaN, which no length equals.
class DecayOverInterval {
public:
    explicit DecayOverInterval(double tau_s) : tau_s_(tau_s) {}

    double operator()(double h_s)
    {
        if (h_s == h_s_[0]) {
            return decay_[0];
        }
        if (h_s == h_s_[1]) {
            return decay_[1];
        }
        const unsigned k = next_;
        next_ ^= 1u;
        h_s_[k] = h_s;
        decay_[k] = std::exp(-h_s / tau_s_);
        return decay_[k];
    }

private:
    double tau_s_;
    std::array<double, 2> h_s_{std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::quiet_NaN()};
    std::array<double, 2> decay_{};
    unsigned next_ = 0; // the entry replaced next
};

} // namespace skuba::sim
