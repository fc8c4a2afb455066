#include "sim/random.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "common/constants.hpp"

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

// Marsaglia and Tsang's ziggurat (128 layers of equal area under exp(-x^2/2)): one 64-bit
// draw per value in about 98.8 % of the draws (the layer from its low 7 bits, a signed
// 53-bit abscissa from its high bits, accepted when it lies inside the layer's inner
// rectangle); the rest go through the wedge test (one exp) or the tail beyond r (logs).
namespace {

constexpr int kLayers = 128;
constexpr double kR = 3.442619855899;         // right edge of the base layer's rectangle
constexpr double kArea = 9.91256303526217e-3; // area of each layer
constexpr double kScale = 4503599627370496.0; // 2^52: the abscissa's range

double half_gauss(double x) { return std::exp(-0.5 * x * x); }

struct Ziggurat {
    // Layer i spans [0, edge[i]] x [height[i], height[i + 1]]; edge[0] is the base layer's
    // equivalent width (its area / f(r)), edge[kLayers] = 0, height[kLayers] = 1.
    std::array<double, kLayers + 1> edge{};
    std::array<double, kLayers + 1> height{};
    std::array<std::int64_t, kLayers> inner{}; // |j| below this: inside the inner rectangle
    std::array<double, kLayers> step{};        // abscissa per unit of j

    Ziggurat()
    {
        edge[0] = kArea / half_gauss(kR);
        edge[1] = kR;
        for (int i = 1; i < kLayers - 1; ++i) {
            edge[i + 1] = std::sqrt(-2.0 * std::log(kArea / edge[i] + half_gauss(edge[i])));
        }
        edge[kLayers] = 0.0;
        for (int i = 0; i <= kLayers; ++i) {
            height[i] = i == 0 ? 0.0 : i == kLayers ? 1.0 : half_gauss(edge[i]);
        }
        for (int i = 0; i < kLayers; ++i) {
            inner[i] = static_cast<std::int64_t>(edge[i + 1] / edge[i] * kScale);
            step[i] = edge[i] / kScale;
        }
    }
};

const Ziggurat &ziggurat()
{
    static const Ziggurat z;
    return z;
}

// (0, 1]: never 0, for a logarithm.
double uniform_open0(std::mt19937_64 &rng)
{
    return static_cast<double>((rng() >> 11) + 1) * (1.0 / 9007199254740992.0);
}

} // namespace

double NormalStream::next()
{
    const Ziggurat &z = ziggurat();
    for (;;) {
        const std::uint64_t u = rng_();
        const unsigned layer = static_cast<unsigned>(u & (kLayers - 1));
        const std::int64_t j = static_cast<std::int64_t>(u) >> 11; // [-2^52, 2^52)
        const double x = static_cast<double>(j) * z.step[layer];
        if ((j < 0 ? -j : j) < z.inner[layer]) {
            return x;
        }
        if (layer == 0) {
            // The tail beyond r (Marsaglia's method): exact, by rejection.
            for (;;) {
                const double a = -std::log(uniform_open0(rng_)) / kR;
                const double b = -std::log(uniform_open0(rng_));
                if (b + b >= a * a) {
                    return j < 0 ? -(kR + a) : kR + a;
                }
            }
        }
        // The wedge between the inner rectangle and the curve.
        const double y = z.height[layer] + uniform01(rng_) * (z.height[layer + 1] - z.height[layer]);
        if (y < half_gauss(x)) {
            return x;
        }
    }
}

} // namespace skuba::sim
