// skuba-experiment: the paper's experiments in the firmware-in-the-loop simulator.
//   skuba-experiment table2 [--csv FILE] [--traces FILE] [--case N] [--carpet K] [--controller NAME]
// runs Table 2 (four cases x three carpets x three wheel controllers, open loop) and writes
// one CSV row per run; --traces writes the time series the figure program plots.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "experiments/calibration_run.hpp"
#include "experiments/table2.hpp"

namespace {

void usage(std::ostream &os)
{
    os << "usage: skuba-experiment table2 [--csv FILE] [--traces FILE] [--case 1..4] [--carpet 0..2]\n"
          "                              [--controller velocity|torque_eq11|torque_exact]\n"
          "       skuba-experiment modified-kinematics [--csv FILE] [--traces FILE]\n"
          "table2: the paper's Table 2 open loop with the firmware in the loop; one CSV row per run\n"
          "to FILE (default: standard output) and, with --traces, the time series.\n"
          "modified-kinematics: section 3.5 on carpets 0 and 2: fit E (skuba-calibrate's routine),\n"
          "then a test path open loop without and with the correction (Figs. 13-14).\n";
}

bool parse_int(const char *s, int lo, int hi, int *out)
{
    char *end = nullptr;
    const long v = std::strtol(s, &end, 10);
    if (end == s || *end != '\0' || v < lo || v > hi) {
        return false;
    }
    *out = static_cast<int>(v);
    return true;
}

int run_table2(int argc, char **argv)
{
    using namespace skuba::experiments;
    std::string csv_path, traces_path;
    int only_case = 0, only_carpet = -1;
    bool one_controller = false;
    WheelController only_controller = WheelController::VelocityPi;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        const bool has_value = i + 1 < argc;
        if (a == "--help" || a == "-h") {
            usage(std::cout);
            return 0;
        } else if (a == "--csv" && has_value) {
            csv_path = argv[++i];
        } else if (a == "--traces" && has_value) {
            traces_path = argv[++i];
        } else if (a == "--case" && has_value && parse_int(argv[i + 1], 1, 4, &only_case)) {
            ++i;
        } else if (a == "--carpet" && has_value && parse_int(argv[i + 1], 0, 2, &only_carpet)) {
            ++i;
        } else if (a == "--controller" && has_value && parse_controller(argv[i + 1], &only_controller)) {
            one_controller = true;
            ++i;
        } else {
            std::cerr << "skuba-experiment: bad argument '" << a << "'\n";
            usage(std::cerr);
            return 2;
        }
    }
    std::ofstream csv_file, traces;
    if (!csv_path.empty()) {
        csv_file.open(csv_path);
        if (!csv_file) {
            std::cerr << "skuba-experiment: cannot write " << csv_path << "\n";
            return 1;
        }
    }
    std::ostream &csv = csv_path.empty() ? std::cout : csv_file;
    if (!traces_path.empty()) {
        traces.open(traces_path);
        if (!traces) {
            std::cerr << "skuba-experiment: cannot write " << traces_path << "\n";
            return 1;
        }
        traces << "case,carpet,controller,t_s,x_m,y_m,theta_rad,along_m,across_m";
        for (int w = 0; w < 4; ++w) {
            traces << ",set" << w << "_rad_s";
        }
        for (int w = 0; w < 4; ++w) {
            traces << ",wheel" << w << "_rad_s";
        }
        traces << "\n";
    }
    csv << table2_csv_header() << "\n";
    Table2Options opt;
    opt.keep_trace = !traces_path.empty();
    for (const Table2Case &c : kTable2Cases) {
        if (only_case != 0 && c.number != only_case) {
            continue;
        }
        for (int carpet = 0; carpet < 3; ++carpet) {
            if (only_carpet >= 0 && carpet != only_carpet) {
                continue;
            }
            for (WheelController ctl : kControllers) {
                if (one_controller && ctl != only_controller) {
                    continue;
                }
                const Table2Result r = skuba::experiments::run_table2(c, carpet, ctl, opt);
                csv << table2_csv_row(r) << "\n" << std::flush;
                std::fprintf(stderr, "case %d carpet %d %-12s along %.3f m, end error %.3f m, heading %.3f rad, path max %.3f m\n",
                             c.number, carpet, controller_name(ctl), r.along_m, r.final_position_error_m,
                             r.final_heading_error_rad, r.path_max_m);
                for (const Table2Sample &s : r.trace) {
                    char buf[512];
                    std::snprintf(buf, sizeof buf,
                                  "%d,%d,%s,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f\n",
                                  c.number, carpet, controller_name(ctl), s.t_s, s.x_m, s.y_m, s.theta_rad,
                                  s.along_m, s.across_m, s.wheel_set_rad_s[0], s.wheel_set_rad_s[1],
                                  s.wheel_set_rad_s[2], s.wheel_set_rad_s[3], s.wheel_rad_s[0], s.wheel_rad_s[1],
                                  s.wheel_rad_s[2], s.wheel_rad_s[3]);
                    traces << buf;
                }
            }
        }
    }
    return 0;
}

int run_modified_kinematics(int argc, char **argv)
{
    using namespace skuba::experiments;
    std::string csv_path, traces_path;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--csv" && i + 1 < argc) {
            csv_path = argv[++i];
        } else if (a == "--traces" && i + 1 < argc) {
            traces_path = argv[++i];
        } else {
            std::cerr << "skuba-experiment: bad argument '" << a << "'\n";
            usage(std::cerr);
            return 2;
        }
    }
    std::ofstream csv_file, traces;
    if (!csv_path.empty()) {
        csv_file.open(csv_path);
    }
    std::ostream &csv = csv_path.empty() ? std::cout : csv_file;
    if (!traces_path.empty()) {
        traces.open(traces_path);
        traces << "carpet,corrected,t_s,x_m,y_m,theta_rad,ideal_x_m,ideal_y_m,ideal_theta_rad\n";
    }
    csv << "carpet,samples,rank,condition,residual,latency_s,e00,e01,e02,e10,e11,e12,e20,e21,e22,"
           "before_final_m,before_rms_m,before_heading_rad,after_final_m,after_rms_m,after_heading_rad\n";
    for (int carpet : {0, 2}) {
        const CalibrationOutcome cal = calibrate_in_simulator(carpet);
        skuba::ai::Calibration c;
        c.fit = cal.fit;
        const PathRun before = run_test_path(carpet, std::nullopt);
        const PathRun after = run_test_path(carpet, skuba::ai::body_correction(c));
        char buf[1024];
        const Eigen::Matrix3d &e = cal.fit.e;
        std::snprintf(buf, sizeof buf,
                      "%d,%zu,%d,%.3f,%.4f,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                      "%.4f\n",
                      carpet, cal.fit.samples, cal.fit.rank, cal.fit.condition_number, cal.fit.residual_rms,
                      cal.latency_s, e(0, 0), e(0, 1), e(0, 2), e(1, 0), e(1, 1), e(1, 2), e(2, 0), e(2, 1), e(2, 2),
                      before.final_error_m, before.rms_error_m, before.final_heading_error_rad, after.final_error_m,
                      after.rms_error_m, after.final_heading_error_rad);
        csv << buf << std::flush;
        std::fprintf(stderr, "carpet %d: path error final %.3f -> %.3f m, rms %.3f -> %.3f m\n", carpet,
                     before.final_error_m, after.final_error_m, before.rms_error_m, after.rms_error_m);
        for (const PathRun *r : {&before, &after}) {
            for (const PathSample &s : r->trace) {
                std::snprintf(buf, sizeof buf, "%d,%d,%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f\n", carpet,
                              r->corrected ? 1 : 0, s.t_s, s.x_m, s.y_m, s.theta_rad, s.ideal_x_m, s.ideal_y_m,
                              s.ideal_theta_rad);
                traces << buf;
            }
        }
    }
    return 0;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(std::cerr);
        return 2;
    }
    const std::string cmd = argv[1];
    if (cmd == "table2") {
        return run_table2(argc, argv);
    }
    if (cmd == "modified-kinematics") {
        return run_modified_kinematics(argc, argv);
    }
    if (cmd == "--help" || cmd == "-h") {
        usage(std::cout);
        return 0;
    }
    std::cerr << "skuba-experiment: unknown experiment '" << cmd << "'\n";
    usage(std::cerr);
    return 2;
}
