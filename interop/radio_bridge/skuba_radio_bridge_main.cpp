// skuba-radio-bridge: radio frames between LCM and a radio base station on a serial
// port (docs/ssl_interop.md, "Radio bridge").
//
//   skuba-radio-bridge --device /dev/ttyACM0 --team blue [--baud 921600] [--stats-s 5]
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <stdexcept>

#include "common/cli.hpp"
#include "interop/radio_bridge/bridge.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

void usage(std::FILE *out)
{
    std::fprintf(out,
                 "usage: skuba-radio-bridge --device PATH [options]\n"
                 "  --device PATH      serial device of the base station (USB CDC), e.g. /dev/ttyACM0\n"
                 "  --team blue|yellow the team whose radio channels are bridged (default blue)\n"
                 "  --baud N           9600 .. 4000000 (default 921600)\n"
                 "  --url URL          LCM URL (default udpm://239.255.76.67:7667?ttl=0)\n"
                 "  --stats-s S        print link statistics every S seconds, 0 = only at exit (default 5)\n"
                 "  --help             this text\n");
}

} // namespace

int main(int argc, char **argv)
{
    skuba::radio_bridge::BridgeOptions opt;
    std::string url = "udpm://239.255.76.67:7667?ttl=0";
    double stats_s = 5.0;
    try {
        skuba::cli::Args args(argc, argv);
        while (args.next()) {
            const std::string &a = args.option();
            if (a == "--help" || a == "-h") {
                usage(stdout);
                return 0;
            } else if (a == "--device") {
                opt.device = args.value();
            } else if (a == "--team") {
                opt.team = skuba::cli::team(a, args.value());
            } else if (a == "--baud") {
                const std::string v = args.value();
                opt.baud = static_cast<int>(skuba::cli::integer(a, v, 9600, 4000000));
                if (!skuba::radio_bridge::baud_supported(opt.baud)) {
                    throw std::invalid_argument(
                        "--baud: '" + v +
                        "' is not one of 9600, 19200, 38400, 57600, 115200, "
                        "230400, 460800, 500000, 921600, 1000000, 2000000, 3000000, 4000000");
                }
            } else if (a == "--url") {
                url = args.value();
            } else if (a == "--stats-s") {
                stats_s = skuba::cli::number(a, args.value(), 0.0, 86400.0);
            } else {
                args.unknown();
            }
        }
        if (opt.device.empty()) {
            throw std::invalid_argument("--device is required");
        }
    } catch (const std::invalid_argument &e) {
        std::fprintf(stderr, "skuba-radio-bridge: %s\n(see skuba-radio-bridge --help)\n", e.what());
        return 2;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    try {
        skuba::Bus bus(url);
        skuba::radio_bridge::Bridge bridge(bus, opt);
        if (!bridge.device_open()) {
            std::fprintf(stderr, "skuba-radio-bridge: %s (retrying)\n", bridge.last_error().c_str());
        }
        const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>(stats_s));
        auto next_report = std::chrono::steady_clock::now() + period;
        while (!g_stop) {
            bus.handle_timeout(1);
            bridge.poll(1);
            if (stats_s > 0 && std::chrono::steady_clock::now() >= next_report) {
                std::fprintf(stderr, "%s\n", bridge.report().c_str());
                next_report += period;
            }
        }
        std::fprintf(stderr, "%s\n", bridge.report().c_str());
    } catch (const std::exception &e) {
        std::fprintf(stderr, "skuba-radio-bridge: %s\n", e.what());
        return 1;
    }
    return 0;
}
