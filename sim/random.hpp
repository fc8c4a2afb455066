// Seeded random streams: every random source of the simulator draws from its own
// std::mt19937_64, seeded from the run seed and a stream id, so that the same run seed
// gives bit-identical results and adding a source does not shift the others.
#pragma once

#include <cstdint>
#include <random>

namespace skuba::sim {

// Stream ids (documented in docs/simulator.md). Robots use their (team, id) so that the
// order in which robots are added does not change their noise.
namespace stream {
constexpr std::uint64_t kCameraBase = 0x100;        // + camera id
constexpr std::uint64_t kRadioBase = 0x1000;        // + channel id given by the caller
constexpr std::uint64_t kRobotSensorBase = 0x10000; // + (team * 16 + robot id)
} // namespace stream

// SplitMix64 finaliser: decorrelates neighbouring seeds and stream ids.
constexpr std::uint64_t mix_seed(std::uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

inline std::mt19937_64 make_rng(std::uint64_t run_seed, std::uint64_t stream_id)
{
    return std::mt19937_64(mix_seed(mix_seed(run_seed) ^ (stream_id * 0xD1B54A32D192ED03ull)));
}

// Portable helpers (the distributions of <random> are implementation-defined; these are
// exact functions of the generator's output, so results match across standard libraries).
inline double uniform01(std::mt19937_64 &rng)
{
    return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); // [0, 1)
}

// Standard normal by Box-Muller (one value per call; the pair's second half is dropped
// to keep the stream stateless).
double standard_normal(std::mt19937_64 &rng);

// Standard normals from one stream by Marsaglia and Tsang's ziggurat: one generator draw
// per value for almost every value, no transcendental call but in the rare wedge and
// tail cases (fewer instructions per value than standard_normal): for the noise drawn
// every physics step. The values are exact draws of the standard normal distribution.
class NormalStream {
public:
    explicit NormalStream(std::mt19937_64 rng) : rng_(rng) {}
    double next();

private:
    std::mt19937_64 rng_;
};

} // namespace skuba::sim
