// Runs the skuba-ai program (path from the build): usage, option errors, exit codes.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#ifndef SKUBA_AI_EXE
#error "SKUBA_AI_EXE must name the skuba-ai executable"
#endif

namespace {

struct ProgramRun {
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

ProgramRun run_ai(const std::string &args)
{
    static int counter = 0;
    // ctest runs each TEST as its own process, possibly in parallel: the pid keeps the files apart.
    const std::string base =
        ::testing::TempDir() + "skuba_ai_" + std::to_string(::getpid()) + "_" + std::to_string(++counter);
    const std::string cmd =
        std::string(SKUBA_AI_EXE) + " " + args + " >" + base + ".out 2>" + base + ".err </dev/null";
    const int status = std::system(cmd.c_str());
    ProgramRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(base + ".out");
    r.err = slurp(base + ".err");
    std::remove((base + ".out").c_str());
    std::remove((base + ".err").c_str());
    return r;
}

TEST(SkubaAiProgram, HelpListsEveryOptionAndExitsWith0)
{
    const ProgramRun r = run_ai("--help");
    EXPECT_EQ(r.exit_code, 0);
    for (const char *opt : {"--team", "--side", "--url", "--latency", "--planner", "--rate", "--duration",
                            "--force-start", "--quiet", "--help"}) {
        EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
    }
    EXPECT_NE(r.out.find("udpm://239.255.76.67:7667?ttl=0"), std::string::npos);
}

TEST(SkubaAiProgram, BadOptionsNameTheProblemAndExitWith2)
{
    const struct {
        const char *args;
        const char *message;
    } cases[] = {
        {"--team red", "--team: 'red'"},
        {"--side up", "--side: 'up'"},
        {"--planner rrt", "--planner: 'rrt'"},
        {"--latency abc", "--latency: 'abc'"},
        {"--latency -0.1", "--latency: '-0.1'"},
        {"--duration", "--duration needs a value"},
        {"--rate 0", "--rate: '0'"},
        {"--frobnicate", "unknown option '--frobnicate'"},
    };
    for (const auto &c : cases) {
        const ProgramRun r = run_ai(c.args);
        EXPECT_EQ(r.exit_code, 2) << c.args;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
        EXPECT_TRUE(r.out.empty()) << c.args;
    }
}

TEST(SkubaAiProgram, AnLcmUrlThatCannotOpenExitsWith1)
{
    const ProgramRun r = run_ai("--url nosuchprovider://x --quiet");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("cannot open LCM"), std::string::npos) << r.err;
}

} // namespace
