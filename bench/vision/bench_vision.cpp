// VisionModule cost: one 2-camera frame of a 6v6 game (12 robots and the ball; the
// robots in the overlap are seen by both cameras), and one estimate().
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "host_ai/vision/vision_module.hpp"
#include "skuba/vision_detection_t.hpp"

namespace {

using skuba::Team;

constexpr double kFrameDtS = 1.0 / 60.0;

struct Scene {
    std::mt19937 rng{7};
    std::normal_distribution<double> noise{0.0, 2.0}; // mm

    static void add_robot(std::vector<skuba::vision_robot_t> &v, int id, double x_mm, double y_mm, double th)
    {
        skuba::vision_robot_t r{};
        r.confidence = 0.9f;
        r.robot_id = id;
        r.x = static_cast<float>(x_mm);
        r.y = static_cast<float>(y_mm);
        r.orientation = static_cast<float>(std::remainder(th, 2 * M_PI));
        v.push_back(r);
    }

    // Camera 0 sees x < 250 mm, camera 1 x > -250 mm.
    skuba::vision_detection_t frame(int k, int cam)
    {
        const double t = k * kFrameDtS;
        skuba::vision_detection_t f{};
        f.t_capture = t;
        f.camera_id = cam;
        f.frame_number = k;
        for (int team = 0; team < 2; ++team) {
            for (int id = 0; id < 6; ++id) {
                const double phase = id + 3.0 * team;
                const double x = 2000.0 * std::sin(0.5 * t + phase);
                const double y = 1500.0 * std::sin(0.7 * t + 2.0 * phase);
                if ((cam == 0 && x > 250.0) || (cam == 1 && x < -250.0))
                    continue;
                auto &v = team == 0 ? f.robots_yellow : f.robots_blue;
                add_robot(v, id, x + noise(rng), y + noise(rng), t + phase + 0.01 * noise(rng) / 2.0);
            }
        }
        const double bx = 1500.0 * std::sin(0.9 * t);
        if (!((cam == 0 && bx > 250.0) || (cam == 1 && bx < -250.0))) {
            skuba::vision_ball_t b{};
            b.confidence = 0.9f;
            b.x = static_cast<float>(bx + noise(rng));
            b.y = static_cast<float>(300.0 + noise(rng));
            f.balls.push_back(b);
        }
        f.n_balls = static_cast<int16_t>(f.balls.size());
        f.n_robots_yellow = static_cast<int16_t>(f.robots_yellow.size());
        f.n_robots_blue = static_cast<int16_t>(f.robots_blue.size());
        return f;
    }
};

std::vector<skuba::vision_detection_t> make_frames(int n)
{
    Scene s;
    std::vector<skuba::vision_detection_t> frames;
    for (int k = 0; k < n; ++k)
        for (int cam = 0; cam < 2; ++cam)
            frames.push_back(s.frame(k, cam));
    return frames;
}

// Both cameras' frames of one capture instant, in order, plus commands for the own six.
void BM_TwoCameraFrame6v6(benchmark::State &state)
{
    const int n = 3600;
    const auto frames = make_frames(n);
    skuba::ai::Config cfg;
    cfg.own_team = Team::Blue;
    skuba::ai::VisionModule vm(cfg);
    std::size_t i = 0;
    for (auto _ : state) {
        if (i + 1 >= frames.size()) {
            state.PauseTiming();
            vm = skuba::ai::VisionModule(cfg);
            i = 0;
            state.ResumeTiming();
        }
        const double t = frames[i].t_capture;
        vm.add_detection(frames[i]);
        vm.add_detection(frames[i + 1]);
        for (int id = 0; id < 6; ++id)
            vm.note_command(id, t + cfg.latency_s, Eigen::Vector3d(1.0, 0.2, 0.5));
        i += 2;
    }
}
BENCHMARK(BM_TwoCameraFrame6v6)->Unit(benchmark::kMicrosecond);

// The same with camera 1's frame delivered before camera 0's (every frame replayed).
void BM_TwoCameraFrame6v6OutOfOrder(benchmark::State &state)
{
    const auto frames = make_frames(3600);
    skuba::ai::Config cfg;
    cfg.own_team = Team::Blue;
    skuba::ai::VisionModule vm(cfg);
    std::size_t i = 0;
    for (auto _ : state) {
        if (i + 1 >= frames.size()) {
            state.PauseTiming();
            vm = skuba::ai::VisionModule(cfg);
            i = 0;
            state.ResumeTiming();
        }
        vm.add_detection(frames[i + 1]);
        vm.add_detection(frames[i]);
        i += 2;
    }
}
BENCHMARK(BM_TwoCameraFrame6v6OutOfOrder)->Unit(benchmark::kMicrosecond);

// estimate(): all tracks to the vision time, own robots across the latency with commands.
void BM_Estimate6v6(benchmark::State &state)
{
    const auto frames = make_frames(120);
    skuba::ai::Config cfg;
    cfg.own_team = Team::Blue;
    skuba::ai::VisionModule vm(cfg);
    for (std::size_t i = 0; i < frames.size(); i += 2) {
        vm.add_detection(frames[i]);
        vm.add_detection(frames[i + 1]);
        for (int id = 0; id < 6; ++id)
            vm.note_command(id, frames[i].t_capture + cfg.latency_s, Eigen::Vector3d(1.0, 0.2, 0.5));
    }
    const double t = frames.back().t_capture;
    for (auto _ : state) {
        skuba::ai::WorldState ws = vm.estimate(t);
        benchmark::DoNotOptimize(ws);
    }
}
BENCHMARK(BM_Estimate6v6)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
