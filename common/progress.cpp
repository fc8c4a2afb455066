#include "common/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace skuba {

ProgressLine::ProgressLine(std::string program, double total_s, std::FILE *out)
    : program_(std::move(program)), total_s_(total_s), out_(out), terminal_(isatty(fileno(out)) == 1)
{
}

std::string ProgressLine::format(double done_s, double sim_s, double wall_s, const std::string &status) const
{
    const double rtf = wall_s > 0.0 ? sim_s / wall_s : 0.0;
    char buf[200];
    if (total_s_ > 0.0) {
        // Time left at the pace so far (wall seconds per second of progress).
        const double left_s = done_s > 0.0 ? std::max(0.0, total_s_ - done_s) * wall_s / done_s : 0.0;
        std::snprintf(buf, sizeof buf,
                      "%s: %3.0f %% (%6.1f s simulated), %5.1fx real time, about %4.0f s left",
                      program_.c_str(), 100.0 * std::min(1.0, done_s / total_s_), sim_s, rtf, left_s);
    } else {
        std::snprintf(buf, sizeof buf, "%s: %7.1f s simulated, %5.1fx real time", program_.c_str(), sim_s,
                      rtf);
    }
    std::string line = buf;
    if (!status.empty()) {
        line += "  " + status;
    }
    return line;
}

void ProgressLine::update(double done_s, double sim_s, double wall_s, const std::string &status)
{
    if (terminal_) {
        const auto now = std::chrono::steady_clock::now();
        if (drawn_ && now - last_draw_ < std::chrono::milliseconds(250)) {
            return;
        }
        last_draw_ = now;
        drawn_ = true;
        std::fprintf(out_, "\r%s\033[K", format(done_s, sim_s, wall_s, status).c_str());
        std::fflush(out_);
        return;
    }
    const double step_s = total_s_ > 0.0 ? total_s_ / 10.0 : 30.0;
    if (done_s + 1e-9 >= next_decile_ * step_s) {
        while (done_s + 1e-9 >= next_decile_ * step_s) {
            ++next_decile_;
        }
        std::fprintf(out_, "%s\n", format(done_s, sim_s, wall_s, status).c_str());
        std::fflush(out_);
    }
}

void ProgressLine::finish()
{
    if (terminal_ && drawn_) {
        std::fputc('\n', out_);
        drawn_ = false;
    }
}

} // namespace skuba
