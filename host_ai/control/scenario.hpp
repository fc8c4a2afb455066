// Seeded random fields for tests, benchmarks and tools: robots scattered over the field,
// a free start and goal at least `min_distance_m` apart.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "host_ai/control/geometry.hpp"

namespace skuba::ai {

struct RandomField {
    std::vector<Eigen::Vector2d> robots_m;
    std::optional<Eigen::Vector2d> ball_m;
    Eigen::Vector2d start_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d goal_m = Eigen::Vector2d::Zero();
    ObstacleMap map; // robots, the ball when present, both defence areas

    RandomField(const FieldGeometry &f, double clearance_m) : map(f, clearance_m) {}
};

// `robots` other robots (non-overlapping), a ball with probability `ball_probability`,
// start and goal free and >= min_distance_m apart. Same seed, same field.
RandomField make_random_field(std::uint64_t seed, int robots, const FieldGeometry &field, double clearance_m,
                              double ball_probability = 0.5, double min_distance_m = 3.0);

} // namespace skuba::ai
