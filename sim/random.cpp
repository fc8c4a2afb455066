#include "sim/random.hpp"

#include "common/constants.hpp"
#include <cmath>

namespace skuba::sim {

double standard_normal(std::mt19937_64 &rng)
{
    double u1 = uniform01(rng);
    const double u2 = uniform01(rng);
    if (u1 < 1e-300) {
        u1 = 1e-300;
    }
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

double NormalStream::next_pair()
{
    double u1 = uniform01(rng_);
    const double u2 = uniform01(rng_);
    if (u1 < 1e-300) {
        u1 = 1e-300;
    }
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = kTwoPi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
}

} // namespace skuba::sim
