#include "host_ai/control/scenario.hpp"

#include "host_ai/control/planners.hpp"

namespace skuba::ai {

using Eigen::Vector2d;

RandomField make_random_field(std::uint64_t seed, int robots, const FieldGeometry &field, double clearance_m,
                              double ball_probability, double min_distance_m)
{
    Rng rng(seed);
    RandomField rf(field, clearance_m);
    const double hx = 0.5 * field.length_m, hy = 0.5 * field.width_m;
    for (int i = 0, tries = 0; i < robots && tries < 10000; ++tries) {
        const Vector2d p(rng.uniform(-hx, hx), rng.uniform(-hy, hy));
        bool ok = true;
        for (const Vector2d &q : rf.robots_m)
            ok = ok && (p - q).norm() >= 2.0 * field.robot_radius_m;
        if (!ok)
            continue;
        rf.robots_m.push_back(p);
        rf.map.add_robot(p);
        ++i;
    }
    if (rng.uniform01() < ball_probability) {
        rf.ball_m = Vector2d(rng.uniform(-hx, hx), rng.uniform(-hy, hy));
        rf.map.add_ball(*rf.ball_m);
    }
    rf.map.add_defense_areas(true, true);
    auto free_point = [&]() {
        for (int t = 0; t < 10000; ++t) {
            const Vector2d p(rng.uniform(-hx, hx), rng.uniform(-hy, hy));
            if (rf.map.point_free(p))
                return p;
        }
        return Vector2d(0.0, 0.0);
    };
    rf.start_m = free_point();
    for (int t = 0; t < 1000; ++t) {
        rf.goal_m = free_point();
        if ((rf.goal_m - rf.start_m).norm() >= min_distance_m)
            break;
    }
    return rf;
}

} // namespace skuba::ai
