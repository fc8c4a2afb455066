// skuba-view: the field in a browser, live from the LCM bus or replayed from a log
// (docs/viewer.md).
//
//   skuba-view                          # live, default LCM URL, http://127.0.0.1:8765/
//   skuba-view --log match.lcmlog       # replay with play, pause, speed, seek, step
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include <unistd.h>

#include "viewer/server.hpp"

namespace {

void usage(std::FILE *out)
{
    std::fprintf(out,
                 "usage: skuba-view [options]\n"
                 "  --log FILE        replay an LCM log (default: live from the bus)\n"
                 "  --lcm-url URL     LCM URL for live mode (default %s)\n"
                 "  --address ADDR    address to listen on (default 127.0.0.1: this machine only)\n"
                 "  --port N          TCP port, 0..65535; 0 picks a free one (default 8765)\n"
                 "  --web-root DIR    the page's files (default: share/skuba/viewer next to bin/)\n"
                 "  --quiet           no summary at exit\n"
                 "  --help            this text\n",
                 skuba::channel::kDefaultUrl);
}

[[noreturn]] void fail(const std::string &msg)
{
    std::fprintf(stderr, "skuba-view: %s\n(see skuba-view --help)\n", msg.c_str());
    std::exit(2);
}

std::string default_web_root(const char *argv0)
{
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    std::string exe = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string(argv0);
    const auto slash = exe.rfind('/');
    const std::string bin = slash == std::string::npos ? "." : exe.substr(0, slash);
    return bin + "/../share/skuba/viewer";
}

} // namespace

int main(int argc, char **argv)
{
    skuba::viewer::ServerOptions opt;
    opt.web_root = default_web_root(argv[0]);
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) {
                fail(a + " needs a value");
            }
            return argv[++i];
        };
        if (a == "--help" || a == "-h") {
            usage(stdout);
            return 0;
        } else if (a == "--log") {
            opt.log_path = value();
        } else if (a == "--lcm-url") {
            opt.lcm_url = value();
        } else if (a == "--address") {
            opt.address = value();
        } else if (a == "--port") {
            const std::string v = value();
            char *end = nullptr;
            const long p = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end != '\0' || p < 0 || p > 65535) {
                fail("--port: '" + v + "' is not a port number in 0..65535");
            }
            opt.port = static_cast<int>(p);
        } else if (a == "--web-root") {
            opt.web_root = value();
        } else if (a == "--quiet") {
            opt.quiet = true;
        } else {
            fail("unknown option '" + a + "'");
        }
    }
    try {
        return skuba::viewer::run_server(opt);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "skuba-view: %s\n", e.what());
        return 1;
    }
}
