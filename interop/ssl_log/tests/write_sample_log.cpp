// Writes a small league log (a referee message after a goal, one tracker frame) to the
// path given, for read_log.py to read with its own reader and the generated Python code.
#include <cstdio>

#include "interop/ssl_log/ssl_log_recorder.hpp"

int main(int argc, char **argv)
{
    if (argc != 2) {
        return 2;
    }
    skuba::ssl_log::Writer w(argv[1]);
    if (!w.ok()) {
        std::fprintf(stderr, "%s\n", w.error().c_str());
        return 1;
    }
    skuba::ssl_log::Recorder rec(w, {});
    skuba::referee_t ref{};
    ref.utime = ref.packet_timestamp = 3'000'000;
    ref.stage = skuba::referee_t::STAGE_NORMAL_FIRST_HALF;
    ref.command = skuba::referee_t::COMMAND_PREPARE_KICKOFF_BLUE;
    ref.yellow.score = 1;
    rec.on_referee(ref);
    skuba::ground_truth_t gt{};
    gt.utime = 3'010'000;
    gt.ball_x = -0.25;
    gt.n_robots = 1;
    gt.robots.resize(1);
    gt.robots[0].team = 1;
    gt.robots[0].robot_id = 2;
    gt.robots[0].x = 1.0;
    rec.on_ground_truth(gt);
    return w.ok() && w.records() == 2 ? 0 : 1;
}
