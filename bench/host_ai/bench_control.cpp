// Benchmarks of host_ai/control (figures in docs/host_ai_control.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "host_ai/control/planners.hpp"
#include "host_ai/control/scenario.hpp"
#include "host_ai/control/trajectory_1d.hpp"
#include "host_ai/control/trajectory_2d.hpp"

namespace {

using namespace skuba::ai;
using Eigen::Vector2d;
using skuba::FieldGeometry;
using skuba::Team;

struct Case2D {
    State2D start, goal;
};

std::vector<Case2D> cases_2d(bool nonzero_final)
{
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Case2D> v(1024);
    for (Case2D &c : v) {
        c.start.pos_m = {4.0 * u(rng), 3.0 * u(rng)};
        c.goal.pos_m = {4.0 * u(rng), 3.0 * u(rng)};
        c.start.vel_m_s = {1.5 * u(rng), 1.0 * u(rng)};
        c.start.angle_rad = 3.0 * u(rng);
        c.goal.angle_rad = 3.0 * u(rng);
        c.start.ang_vel_rad_s = 2.0 * u(rng);
        if (nonzero_final)
            c.goal.vel_m_s = {0.8 * u(rng), 0.5 * u(rng)};
    }
    return v;
}

const Limits2D kLimits{3.0, 2.0, 2.5, 1.6, 20.0, 6.0}; // forward / sideways

void BM_Trajectory1DTime(benchmark::State &st)
{
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<std::array<double, 3>> v(1024);
    for (auto &c : v)
        c = {4.0 * u(rng), 2.0 * u(rng), 0.5 * u(rng)};
    std::size_t i = 0;
    for (auto _ : st) {
        const auto &c = v[i++ & 1023];
        benchmark::DoNotOptimize(trajectory_1d_time(c[0], c[1], c[2], 3.0, 2.0));
    }
}
BENCHMARK(BM_Trajectory1DTime);

void BM_Trajectory1DProfile(benchmark::State &st)
{
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<std::array<double, 3>> v(1024);
    for (auto &c : v)
        c = {4.0 * u(rng), 2.0 * u(rng), 0.5 * u(rng)};
    std::size_t i = 0;
    for (auto _ : st) {
        const auto &c = v[i++ & 1023];
        benchmark::DoNotOptimize(trajectory_1d(c[0], c[1], c[2], 3.0, 2.0));
    }
}
BENCHMARK(BM_Trajectory1DProfile);

// One full Trajectory_2D: split search, both axis profiles, rotation fit.
void BM_Trajectory2D(benchmark::State &st)
{
    const auto v = cases_2d(st.range(0) != 0);
    std::size_t i = 0;
    int fallbacks = 0;
    double iterations = 0.0;
    for (auto _ : st) {
        const Case2D &c = v[i++ & 1023];
        const Trajectory2D tr = trajectory_2d(c.start, c.goal, kLimits);
        fallbacks += tr.sync != SyncStatus::Synchronised;
        iterations += tr.iterations;
        benchmark::DoNotOptimize(tr);
    }
    st.counters["search_steps"] = benchmark::Counter(iterations / static_cast<double>(st.iterations()));
    st.counters["not_equal_min_times_share"] =
        benchmark::Counter(static_cast<double>(fallbacks) / static_cast<double>(st.iterations()));
}
BENCHMARK(BM_Trajectory2D)->Arg(0)->Arg(1)->ArgName("nonzero_final_vel");

// 6v6: the 11 other robots and the ball, both defence areas; only fields where the
// straight line is blocked (otherwise ERRT returns at once).
std::vector<RandomField> fields_6v6(int n)
{
    std::vector<RandomField> v;
    const FieldGeometry f;
    for (std::uint64_t seed = 1; static_cast<int>(v.size()) < n; ++seed) {
        RandomField rf = make_random_field(seed, 11, f, f.robot_radius_m + 0.02, 1.0, 4.0);
        if (rf.map.point_free(rf.start_m) && rf.map.point_free(rf.goal_m) &&
            !rf.map.segment_free(rf.start_m, rf.goal_m)) {
            v.push_back(std::move(rf));
        }
    }
    return v;
}

// A new field every plan (no useful cache): the cold-start cost.
void BM_ErrtPlan6v6(benchmark::State &st)
{
    const auto fields = fields_6v6(256);
    ErrtPlanner errt;
    std::size_t i = 0;
    int failed = 0;
    for (auto _ : st) {
        const RandomField &rf = fields[i++ % fields.size()];
        errt.clear_cache();
        const PlanResult r = errt.plan(rf.map, rf.start_m, rf.goal_m);
        failed += !r.found();
        benchmark::DoNotOptimize(r);
    }
    st.counters["failed_share"] =
        benchmark::Counter(static_cast<double>(failed) / static_cast<double>(st.iterations()));
}
BENCHMARK(BM_ErrtPlan6v6)->Unit(benchmark::kMillisecond);

// Re-planning the same field frame after frame (the waypoint cache helps).
void BM_ErrtReplan6v6(benchmark::State &st)
{
    const auto fields = fields_6v6(16);
    ErrtPlanner errt;
    std::size_t i = 0;
    for (auto _ : st) {
        const RandomField &rf = fields[(i++ / 64) % fields.size()];
        benchmark::DoNotOptimize(errt.plan(rf.map, rf.start_m, rf.goal_m));
    }
}
BENCHMARK(BM_ErrtReplan6v6)->Unit(benchmark::kMillisecond);

void BM_SubGoalPlan6v6(benchmark::State &st)
{
    const auto fields = fields_6v6(256);
    const SubGoalPlanner sub;
    std::size_t i = 0;
    int failed = 0;
    for (auto _ : st) {
        const RandomField &rf = fields[i++ % fields.size()];
        const PlanResult r = sub.plan(rf.map, rf.start_m, rf.goal_m);
        failed += !r.found();
        benchmark::DoNotOptimize(r);
    }
    st.counters["failed_share"] =
        benchmark::Counter(static_cast<double>(failed) / static_cast<double>(st.iterations()));
}
BENCHMARK(BM_SubGoalPlan6v6)->Unit(benchmark::kMillisecond);

// Path quality: ERRT + smoothing against the visibility-graph shortest path (32-gons),
// over 200 blocked 6v6 fields. Counters: mean, median, 90th percentile and max ratio.
void BM_ErrtPathLengthRatio(benchmark::State &st)
{
    const auto fields = fields_6v6(200);
    VisibilityGraphConfig vcfg;
    vcfg.circle_vertices = 32;
    const VisibilityGraphPlanner vg(vcfg);
    std::vector<double> ratios;
    for (auto _ : st) {
        ratios.clear();
        ErrtPlanner errt;
        for (const RandomField &rf : fields) {
            errt.clear_cache();
            const PlanResult ref = vg.plan(rf.map, rf.start_m, rf.goal_m);
            const PlanResult e = errt.plan(rf.map, rf.start_m, rf.goal_m);
            if (ref.found() && e.found())
                ratios.push_back(e.length_m() / ref.length_m());
        }
    }
    std::sort(ratios.begin(), ratios.end());
    double sum = 0.0;
    for (double r : ratios)
        sum += r;
    const auto at = [&](double q) { return ratios[static_cast<std::size_t>(q * (ratios.size() - 1))]; };
    st.counters["fields"] = static_cast<double>(ratios.size());
    st.counters["ratio_mean"] = sum / static_cast<double>(ratios.size());
    st.counters["ratio_median"] = at(0.5);
    st.counters["ratio_p90"] = at(0.9);
    st.counters["ratio_max"] = ratios.back();
}
BENCHMARK(BM_ErrtPathLengthRatio)->Unit(benchmark::kMillisecond)->Iterations(1);

// Deterministic driver for instruction counts (valgrind --tool=callgrind): every case of
// the benchmark set `reps` times through one non-inlined function, so that
//   valgrind --tool=callgrind --toggle-collect='*run_2d_cases*' bench_ai_control --count-2d 1 20
// gives the instructions of 1024 * reps calls.
[[gnu::noinline]] double run_2d_cases(const std::vector<Case2D> &cases, int reps)
{
    double sum = 0.0;
    for (int r = 0; r < reps; ++r) {
        for (const Case2D &c : cases)
            sum += trajectory_2d(c.start, c.goal, kLimits).total_time_s;
    }
    return sum;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc >= 3 && std::string(argv[1]) == "--count-2d") {
        const bool nonzero = std::atoi(argv[2]) != 0;
        const int reps = argc >= 4 ? std::max(1, std::atoi(argv[3])) : 10;
        const auto cases = cases_2d(nonzero);
        const double sum = run_2d_cases(cases, reps);
        std::printf("calls %d checksum %.9g\n", reps * static_cast<int>(cases.size()), sum);
        return 0;
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
