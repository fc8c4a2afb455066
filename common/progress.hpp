// A progress line for long runs on standard error: on a terminal one line refreshed a few
// times a second; otherwise (a CI log, a file) one line per 10 % of the run.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace skuba {

class ProgressLine {
public:
    // total_s: the run's length in the seconds that measure its progress (simulated
    // seconds, or game seconds of a match; 0: unknown, then a line per 30 s off a terminal).
    explicit ProgressLine(std::string program, double total_s, std::FILE *out = stderr);

    // done_s: progress so far, in the unit of total_s; sim_s: simulated time now; wall_s:
    // wall-clock seconds since the start; status: what else to show (stage, score...).
    void update(double done_s, double sim_s, double wall_s, const std::string &status);
    // Ends the terminal line (nothing off a terminal).
    void finish();

private:
    std::string format(double done_s, double sim_s, double wall_s, const std::string &status) const;

    std::string program_;
    double total_s_;
    std::FILE *out_;
    bool terminal_;
    std::chrono::steady_clock::time_point last_draw_{};
    int next_decile_ = 1;
    bool drawn_ = false;
};

} // namespace skuba
