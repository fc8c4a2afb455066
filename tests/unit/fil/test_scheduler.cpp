#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/fil/scheduler.hpp"

namespace skuba::sim {
namespace {

TEST(Scheduler, EveryRateOfTheSystemIsAnExactNumberOfClocks)
{
    EXPECT_EQ(clocks_per_period(20'000), 1500);
    EXPECT_EQ(clocks_per_period(600), 50'000);
    EXPECT_EQ(clocks_per_period(60), 500'000);
    EXPECT_EQ(clocks_per_period(1'000), 30'000);
    EXPECT_EQ(clocks_from_seconds(1.0), kClockHz);
}

TEST(Scheduler, OneSimulatedSecondRuns600FirmwareTicksAnd60CameraFrames)
{
    Scheduler s;
    const size_t physics = s.add("physics", clocks_per_period(1000), 0, [](int64_t) {});
    const size_t firmware = s.add("firmware", clocks_per_period(600), 0, [](int64_t) {});
    const size_t camera = s.add("camera", clocks_per_period(60), 0, [](int64_t) {});
    s.run_until(kClockHz - 1); // [0, 1 s)
    EXPECT_EQ(s.runs(physics), 1000u);
    EXPECT_EQ(s.runs(firmware), 600u);
    EXPECT_EQ(s.runs(camera), 60u);
    EXPECT_EQ(s.now(), kClockHz - 1);
}

TEST(Scheduler, TasksDueTogetherRunInTheOrderTheyWereAdded)
{
    Scheduler s;
    std::vector<std::string> log;
    s.add("physics", 30'000, 0, [&](int64_t t) { log.push_back("p" + std::to_string(t)); });
    s.add("firmware", 50'000, 0, [&](int64_t t) { log.push_back("f" + std::to_string(t)); });
    s.add("camera", 150'000, 0, [&](int64_t t) { log.push_back("c" + std::to_string(t)); });
    s.run_until(150'000);
    const std::vector<std::string> want = {"p0",     "f0",      "c0",      "p30000",  "f50000",  "p60000",
                                           "p90000", "f100000", "p120000", "p150000", "f150000", "c150000"};
    EXPECT_EQ(log, want);
}

TEST(Scheduler, RunningInPiecesGivesTheSameEventsAsRunningAtOnce)
{
    auto record = [](const std::vector<int64_t> &stops) {
        Scheduler s;
        std::vector<int64_t> events;
        s.add("a", 1500, 7, [&](int64_t t) { events.push_back(t); });
        s.add("b", 50'000, 0, [&](int64_t t) { events.push_back(-t); });
        for (int64_t stop : stops) {
            s.run_until(stop);
        }
        return events;
    };
    EXPECT_EQ(record({1'000'000}), record({1, 49'999, 50'000, 333'333, 1'000'000}));
}

TEST(Scheduler, APeriodChangeTakesEffectAfterTheNextRun)
{
    Scheduler s;
    std::vector<int64_t> at;
    const size_t cam = s.add("camera", 500'000, 0, [&](int64_t t) { at.push_back(t); });
    s.run_until(0);
    s.set_period(cam, 400'000); // 60 Hz -> 75 Hz
    s.run_until(1'300'000);
    EXPECT_EQ(at, (std::vector<int64_t>{0, 500'000, 900'000, 1'300'000}));
}

TEST(Scheduler, RejectsANonPositivePeriod)
{
    Scheduler s;
    EXPECT_THROW(s.add("x", 0, 0, [](int64_t) {}), std::invalid_argument);
    EXPECT_THROW(s.add("x", 10, -1, [](int64_t) {}), std::invalid_argument);
}

} // namespace
TEST(Scheduler, AStopFromATaskEndsTheRunAtThatInstantAndTheRestOfTheInstantRunsNext)
{
    Scheduler s;
    std::vector<std::string> order;
    s.add("a", 10, 0, [&](int64_t t) {
        order.push_back("a" + std::to_string(t));
        if (t == 20) {
            s.stop();
        }
    });
    s.add("b", 10, 0, [&](int64_t t) { order.push_back("b" + std::to_string(t)); });
    s.run_until(100);
    EXPECT_EQ(s.now(), 20);
    s.run_until(30);
    EXPECT_EQ(s.now(), 30);
    const std::vector<std::string> expected = {"a0", "b0", "a10", "b10", "a20", "b20", "a30", "b30"};
    EXPECT_EQ(order, expected);
}

} // namespace skuba::sim
