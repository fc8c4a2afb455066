// Runs the skuba-traj tool (path from the build) and checks its output against the library.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "host_ai/control/trajectory_1d.hpp"

#ifndef SKUBA_TRAJ_EXE
#error "SKUBA_TRAJ_EXE must name the skuba-traj executable"
#endif

namespace skuba::ai {
namespace {

struct ToolRun {
    int exit_code = -1;
    std::string out, err;
};

std::string slurp(const std::string &path)
{
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

ToolRun run_tool(const std::string &args, const std::string &input)
{
    static int counter = 0;
    // ctest runs each test in its own process, in parallel: the pid keeps their files apart.
    const std::string base =
        ::testing::TempDir() + "skuba_traj_" + std::to_string(::getpid()) + "_" + std::to_string(++counter);
    {
        std::ofstream in(base + ".in");
        in << input;
    }
    const std::string cmd = std::string("'") + SKUBA_TRAJ_EXE + "' " + args + " < '" + base + ".in' > '" +
                            base + ".out' 2> '" + base + ".err'";
    const int status = std::system(cmd.c_str());
    ToolRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(base + ".out");
    r.err = slurp(base + ".err");
    return r;
}

std::vector<std::string> lines(const std::string &s)
{
    std::vector<std::string> v;
    std::stringstream ss(s);
    for (std::string l; std::getline(ss, l);)
        v.push_back(l);
    return v;
}

TEST(SkubaTraj, BatchPrintsOneTotalTimePerLineEqualToLibraryAt9Digits)
{
    struct C {
        double d, v0, v1, a, v;
    };
    const std::vector<C> cases = {{1.0, 0.0, 0.0, 3.0, 2.0},     {-2.5, 0.5, 0.0, 2.0, 1.5},
                                  {0.1, 2.0, 0.0, 1.0, 3.0},     {1.0, 0.0, -1.0, 1.0, 2.0},
                                  {5.0, 3.0, 0.0, 2.0, 2.0},     {0.0, 0.7, 0.7, 1.0, 1.0},
                                  {-0.01, -1.0, -1.0, 1.0, 1.0}, {3.0, -1.2, 0.8, 4.0, 2.5}};
    std::string input;
    char buf[256];
    for (const C &c : cases) {
        std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g\n", c.d, c.v0, c.v1, c.a, c.v);
        input += buf;
    }
    input += " 2 , 0 , 0 , 3 , 2 \r\n"; // spaces and a CRLF ending are accepted
    const ToolRun r = run_tool("1d --batch", input);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto out = lines(r.out);
    ASSERT_EQ(out.size(), cases.size() + 1);
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const C &c = cases[i];
        std::snprintf(buf, sizeof buf, "%.9g", trajectory_1d_time(c.d, c.v0, c.v1, c.a, c.v));
        EXPECT_EQ(out[i], buf) << "line " << i + 1;
    }
    std::snprintf(buf, sizeof buf, "%.9g", trajectory_1d_time(2, 0, 0, 3, 2));
    EXPECT_EQ(out.back(), buf);
}

TEST(SkubaTraj, BatchNonNumberFailsWithExitCode2AndLineNumber)
{
    const ToolRun r = run_tool("1d --batch", "1,0,0,3,2\n1,abc,0,3,2\n");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not a finite number"), std::string::npos) << r.err;
}

TEST(SkubaTraj, BatchNonPositiveLimitsFailWithLineNumber)
{
    ToolRun r = run_tool("1d --batch", "1,0,0,0,2\n");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("line 1: A must be > 0"), std::string::npos) << r.err;
    r = run_tool("1d --batch", "1,0,0,3,2\n1,0,0,3,2\n1,0,0,3,-1\n");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("line 3: V must be > 0"), std::string::npos) << r.err;
}

TEST(SkubaTraj, BatchWrongFieldCountFailsWithLineNumber)
{
    ToolRun r = run_tool("1d --batch", "1,0,0,3\n");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("line 1: expected 5"), std::string::npos) << r.err;
    r = run_tool("1d --batch", "1,0,0,3,2\n\n");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;
    r = run_tool("1d --batch", "1,0,0,3,2,9\n");
    EXPECT_EQ(r.exit_code, 2);
    r = run_tool("1d --batch", "1,0,0,3,nan\n");
    EXPECT_EQ(r.exit_code, 2);
}

TEST(SkubaTraj, SingleProfilePrintsTotalTimeCommandAndCsvSamples)
{
    const ToolRun r = run_tool("1d --distance 1 --v0 0 --v1 0 --acc 3 --vel 2 --dt 0.1", "");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    char buf[64];
    std::snprintf(buf, sizeof buf, "# total_time_s %.9g", trajectory_1d_time(1, 0, 0, 3, 2));
    EXPECT_NE(r.out.find(buf), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("# next_frame_acc_m_s2 3"), std::string::npos) << r.out;
    const auto l = lines(r.out);
    std::size_t header = 0;
    while (header < l.size() && l[header] != "t_s,pos_m,vel_m_s,acc_m_s2")
        ++header;
    ASSERT_LT(header, l.size());
    EXPECT_EQ(l.size() - header - 1, 13u);                          // 0, 0.1, ..., 1.1, 1.1547
    EXPECT_NE(l.back().find(",1,"), std::string::npos) << l.back(); // ends at 1 m
}

TEST(SkubaTraj, TwoDimensionalProfileReportsSyncStatus)
{
    const ToolRun r = run_tool("2d --start 0,0,0,1,0,0 --goal 0.3,1,0,1.5,0.5,0 --acc 3 --vel 2", "");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("# sync synchronised_slowed_axis"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("t_s,x_m,y_m,angle_rad,vx_m_s,vy_m_s,w_rad_s"), std::string::npos);
}

TEST(SkubaTraj, TwoDimensionalBatchReportsStatusPerLineAndShares)
{
    // The documented gap case (slowed axis) and a rest-to-rest move (synchronised).
    const std::string input = "0,0,0,1,0,0,0.3,1,0,1.5,0.5,0,3,3,2,2\n"
                              "0,0,0,0,0,0,1,1,0,0,0,0,3,2,2.5,1.6\n";
    ToolRun r = run_tool("2d --batch", input);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto out = lines(r.out);
    ASSERT_EQ(out.size(), 2u + 4u);
    EXPECT_EQ(out[0].rfind("synchronised_slowed_axis,", 0), 0u) << out[0];
    EXPECT_EQ(out[1].rfind("synchronised,", 0), 0u) << out[1];
    EXPECT_EQ(out[2], "# share synchronised 0.500000");
    r = run_tool("2d --batch --fallback reduce", input);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(lines(r.out)[0].rfind("fallback_reduced_final_velocity,", 0), 0u) << r.out;
    r = run_tool("2d --batch", "1,2,3\n");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("line 1: expected 16"), std::string::npos) << r.err;
    r = run_tool("2d --batch --fallback sometimes", input);
    EXPECT_EQ(r.exit_code, 2);
}

TEST(SkubaTraj, PlanPrintsOneJsonObjectWithBothPlannersThatReachTheGoal)
{
    const ToolRun r = run_tool("plan --seed 28 --robots 16", "");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.front(), '{');
    EXPECT_NE(r.out.find("\"name\": \"errt\", \"found\": true"), std::string::npos);
    EXPECT_NE(r.out.find("\"name\": \"subgoal\", \"found\": true"), std::string::npos);
    EXPECT_NE(r.out.find("\"reached\": true"), std::string::npos);
    EXPECT_EQ(run_tool("plan --seed -1", "").exit_code, 2);
    EXPECT_EQ(run_tool("plan", "").exit_code, 2);
}

TEST(SkubaTraj, HelpExitsZeroAndUnknownOptionExitsTwo)
{
    ToolRun r = run_tool("--help", "");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("1d --batch"), std::string::npos);
    r = run_tool("1d --distance 1 --acc 3 --vel 2 --bogus 1", "");
    EXPECT_EQ(r.exit_code, 2);
    r = run_tool("1d --distance 1 --acc -3 --vel 2", "");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--acc must be > 0"), std::string::npos);
}

} // namespace
} // namespace skuba::ai
