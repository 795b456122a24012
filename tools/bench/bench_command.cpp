// tritonz-bench command: how long a pilot command takes to come back as thruster outputs through
// the real tritonz-propulsion process, against a bare DDS echo of the same sample sizes measured
// in the same run; and how long from launching propulsion to the first output that reflects a
// command; and what the RTPS guard costs on the UDP path, with and without it in the same run.
// Prints medians, p99 and ratios; the machine is noisy, so read medians.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <fcntl.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <tuple>
#include <mutex>
#include <thread>

#include "bench_support.hpp"
#include "tritonz/common/rtps_guard.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/runtime/participant.hpp"
#include "tritonz/runtime/pilot_client.hpp"

extern char** environ;

namespace tritonz::bench {

// Alternates one round trip on each path, so both see the same machine noise.
std::pair<Stats, Stats> measure_interleaved(RoundTrip& a, RoundTrip& b, int samples) {
    std::vector<double> va;
    std::vector<double> vb;
    std::size_t lost_a = 0;
    std::size_t lost_b = 0;
    for (int i = 0; i < samples + 50; ++i) {
        // Small efforts inside the pilot range; alternating keeps every output a real change.
        const double surge = i % 2 ? 0.02 : 0.0;
        const auto la = a.once(surge);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        const auto lb = b.once(surge);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        if (i < 50) {
            continue;  // warm-up: discovery settling, caches
        }
        la ? va.push_back(*la) : void(++lost_a);
        lb ? vb.push_back(*lb) : void(++lost_b);
    }
    return {summarise(va, lost_a), summarise(vb, lost_b)};
}

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// The echo's topics: the same types and QoS classes as pilot/command and propulsion/thrusters.
constexpr TopicSpec<msg::PilotCommand, msg::PilotCommandPubSubType> kEchoIn{"bench/command", QosClass::Command, Writers::Pilot};
constexpr TopicSpec<msg::ThrusterOutputs, msg::ThrusterOutputsPubSubType> kEchoOut{"bench/outputs", QosClass::Telemetry, Writers::Vehicle};

// Child mode: answers every command with a six-thruster output carrying its seq, nothing else.
int run_echo(const std::string& vehicle, Path path) {
    ShutdownSignal shutdown;
    Participant p(bench_options(vehicle, path));
    auto out = p.make_writer(kEchoOut);
    std::mutex m;
    msg::ThrusterOutputs reply;
    reply.thrusters().resize(6);
    for (std::size_t i = 0; i < 6; ++i) {
        reply.thrusters()[i].name("thruster" + std::to_string(i));
    }
    auto in = p.make_reader(kEchoIn, [&](const msg::PilotCommand& c) {
        std::lock_guard lock(m);
        reply.command_seq(c.hdr().seq());
        reply.thrusters()[0].effort(c.surge());
        out.publish(reply);
    });
    shutdown.wait_for(std::chrono::hours(1));
    return 0;
}

// Commands offered at `rate` per second for `window`, and the share answered: best effort, so
// this is what the transports and the echo carry at that load, guard or not.
constexpr double kOfferedPerSecond = 10000;
double answered_per_second(RoundTrip& rt, Duration window) {
    rt.reset();
    const auto t0 = Clock::now();
    const auto period = std::chrono::duration<double>(1.0 / kOfferedPerSecond);
    for (int i = 0; Clock::now() - t0 < window; ++i) {
        rt.publish(i % 2 ? 0.02 : 0.0);
        std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(period * (i + 1)));
    }
    std::this_thread::sleep_for(50ms);  // the last answers in flight
    return static_cast<double>(rt.received()) / to_seconds(window);
}

struct GuardFigures {
    Stats guarded, unguarded;
    double guarded_rate = 0, unguarded_rate = 0;  // medians, answers per second
    double check_ns = 0;                          // per recorded datagram
    double check_mb_s = 0;
    std::size_t corpus = 0;
};

// The RTPS guard's cost on the network path: two echo pairs over UDP only, one guarded on both
// ends and one not, measured turn about; and the check alone over the recorded corpus.
GuardFigures measure_guard(int samples, const std::string& self, const std::string& log) {
    const std::string guarded_vehicle = fmt::format("benchg{}", getpid());
    const std::string unguarded_vehicle = fmt::format("benchu{}", getpid());
    const pid_t echo_g = spawn({self, "--echo", guarded_vehicle, "--udp"}, log);
    const pid_t echo_u = spawn({self, "--echo", unguarded_vehicle, "--udp", "--no-guard"}, log);
    GuardFigures f;
    {
        Participant pg(bench_options(guarded_vehicle, {true, true}));
        Participant pu(bench_options(unguarded_vehicle, {true, false}));
        RoundTrip g(pg, kEchoIn, kEchoOut);
        RoundTrip u(pu, kEchoIn, kEchoOut);
        if (!g.wait_connected(10s) || !u.wait_connected(10s)) {
            stop(echo_g);
            stop(echo_u);
            throw std::runtime_error("the UDP echoes never matched (log: " + log + ")");
        }
        std::tie(f.guarded, f.unguarded) = measure_interleaved(g, u, samples);
        std::vector<double> rg, ru;
        for (int round = 0; round < 5; ++round) {
            rg.push_back(answered_per_second(g, 300ms));
            ru.push_back(answered_per_second(u, 300ms));
        }
        std::sort(rg.begin(), rg.end());
        std::sort(ru.begin(), ru.end());
        f.guarded_rate = rg[rg.size() / 2];
        f.unguarded_rate = ru[ru.size() / 2];
    }
    stop(echo_g);
    stop(echo_u);

    std::vector<std::vector<std::uint8_t>> corpus;
    std::size_t bytes = 0;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(TRITONZ_RTPS_CORPUS_DIR, ec)) {
        std::ifstream in(e.path(), std::ios::binary);
        corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        bytes += corpus.back().size();
    }
    f.corpus = corpus.size();
    if (!corpus.empty()) {
        std::size_t passes = 0, ok = 0;
        const auto t0 = Clock::now();
        while (Clock::now() - t0 < 200ms) {
            for (const auto& d : corpus) {
                ok += check_rtps_datagram(d.data(), d.size()).ok() ? 1 : 0;
            }
            ++passes;
        }
        const double secs = to_seconds(Clock::now() - t0);
        f.check_ns = secs * 1e9 / static_cast<double>(passes * corpus.size());
        f.check_mb_s = static_cast<double>(passes * bytes) / secs / 1e6;
        if (ok != passes * corpus.size()) {
            throw std::runtime_error("the guard rejected a recorded datagram: see unit_common's corpus test");
        }
    }
    return f;
}

int run_bench(int samples, int startups, const std::string& self, const std::string& propulsion) {
    const std::string vehicle = fmt::format("bench{}", getpid());
    const std::string log = "/tmp/tritonz-bench-" + std::to_string(getpid()) + ".log";
    Participant p(bench_options(vehicle));
    setenv("TRITONZ_VEHICLE", vehicle.c_str(), 1);

    // 1. Baseline: a bare two-hop DDS echo in its own process; 2. the real propulsion process,
    // armed, on the sim backend. Both run at once and are measured turn about.
    const pid_t echo = spawn({self, "--echo", vehicle}, log);
    const pid_t prop = spawn({propulsion, "--backend", "sim", "--log-level", "warn"}, log);
    RoundTrip raw(p, kEchoIn, kEchoOut);
    RoundTrip through(p, topics::pilot_command, topics::propulsion_thrusters);
    if (!raw.wait_connected(10s) || !through.wait_connected(10s)) {
        stop(echo);
        stop(prop);
        throw std::runtime_error("the echo or tritonz-propulsion never matched (log: " + log + ")");
    }
    const auto armed = arm_through(p, through);
    if (!armed.ok()) {
        stop(echo);
        stop(prop);
        throw std::runtime_error("tritonz-propulsion did not arm: " + armed.message + " (log: " + log + ")");
    }
    const auto [base, prop_stats] = measure_interleaved(raw, through, samples);
    stop(echo);
    stop(prop);

    // 3. Start-up: from launching propulsion to the first output reflecting a command.
    std::vector<double> starts;
    for (int run = 0; run < startups; ++run) {
        std::this_thread::sleep_for(300ms);
        through.reset();
        const auto t0 = Clock::now();
        const pid_t pid = spawn({propulsion, "--backend", "sim", "--log-level", "warn"}, log);
        std::optional<double> took;
        while (Clock::now() - t0 < 10s) {
            through.publish(0.0);  // a pilot at 200 Hz, already in the data space
            std::this_thread::sleep_for(5ms);
            if (through.last_seq() != 0) {
                took = std::chrono::duration<double>(Clock::now() - t0).count();
                break;
            }
        }
        stop(pid);
        if (!took) {
            throw std::runtime_error("propulsion gave no output within 10 s of launch (log: " + log + ")");
        }
        starts.push_back(*took);
    }
    std::sort(starts.begin(), starts.end());
    const double start_median = starts[starts.size() / 2];
    const GuardFigures guard = measure_guard(samples, self, log);
    std::remove(log.c_str());

    const double ratio = base.p50 > 0 ? prop_stats.p50 / base.p50 : 0;
    std::cout << fmt::format("command latency, {} samples each (microseconds)\n", samples)
              << fmt::format("  {:<32} p50 {:8.1f}  p99 {:8.1f}  max {:8.1f}  lost {}\n", "bare DDS two-hop echo", base.p50,
                             base.p99, base.max, base.lost)
              << fmt::format("  {:<32} p50 {:8.1f}  p99 {:8.1f}  max {:8.1f}  lost {}\n", "through tritonz-propulsion",
                             prop_stats.p50, prop_stats.p99, prop_stats.max, prop_stats.lost)
              << fmt::format("  ratio p50 propulsion / echo: {:.2f}  (target <= 1.5)\n", ratio)
              << fmt::format("  p99 through propulsion: {:.3f} ms  (target < 2 ms)\n", prop_stats.p99 / 1000)
              << fmt::format("start-up to first output reflecting a command, {} launches (s)\n", startups)
              << fmt::format("  median {:.3f}  min {:.3f}  max {:.3f}  (target < 1.5 s; the paper: 6-8 s)\n", start_median,
                             starts.front(), starts.back());
    const double guard_ratio = guard.unguarded.p50 > 0 ? guard.guarded.p50 / guard.unguarded.p50 : 0;
    const double rate_ratio = guard.unguarded_rate > 0 ? guard.guarded_rate / guard.unguarded_rate : 0;
    std::cout << fmt::format("RTPS guard on the UDP path (echo over UDPv4 only, {} samples each, microseconds; "
                             "answers/s at {:.0f} commands/s offered)\n", samples, kOfferedPerSecond)
              << fmt::format("  {:<32} p50 {:8.1f}  p99 {:8.1f}  lost {}  answers/s {:8.0f}\n", "without the guard",
                             guard.unguarded.p50, guard.unguarded.p99, guard.unguarded.lost, guard.unguarded_rate)
              << fmt::format("  {:<32} p50 {:8.1f}  p99 {:8.1f}  lost {}  answers/s {:8.0f}\n", "with the guard",
                             guard.guarded.p50, guard.guarded.p99, guard.guarded.lost, guard.guarded_rate)
              << fmt::format("  ratio p50 with / without: {:.2f}; answers/s with / without: {:.2f}  (no pass mark: within noise of 1.0)\n",
                             guard_ratio, rate_ratio)
              << fmt::format("  the check alone: {:.0f} ns per recorded datagram, {:.0f} MB/s ({} datagrams)\n", guard.check_ns,
                             guard.check_mb_s, guard.corpus);
    const bool ok = ratio <= 1.5 && prop_stats.p99 < 2000 && start_median < 1.5;
    std::cout << (ok ? "all targets met\n" : "TARGETS MISSED\n");
    return ok ? 0 : 3;
}

}  // namespace

}  // namespace tritonz::bench

int main(int argc, char** argv) {
    if (argc >= 3 && std::strcmp(argv[1], "--echo") == 0) {
        tritonz::bench::Path path;
        for (int i = 3; i < argc; ++i) {
            path.udp_only |= std::strcmp(argv[i], "--udp") == 0;
            path.guard &= std::strcmp(argv[i], "--no-guard") != 0;
        }
        return tritonz::bench::run_echo(argv[2], path);
    }
    CLI::App app{"tritonz-bench: command latency and start-up against a bare DDS baseline"};
    app.require_subcommand(1);
    int samples = 1000;
    int startups = 5;
    std::string propulsion = TRITONZ_PROPULSION_BIN;
    auto* cmd = app.add_subcommand("command", "pilot command to thruster output, and start-up time");
    cmd->add_option("--samples", samples, "round trips per measurement")->check(CLI::Range(10, 1000000))->capture_default_str();
    cmd->add_option("--startups", startups, "launches for the start-up figure")->check(CLI::Range(1, 100))->capture_default_str();
    cmd->add_option("--propulsion", propulsion, "tritonz-propulsion binary")->capture_default_str();
    auto* vid = app.add_subcommand("video", "video capture to receipt and to the browser, and command latency under video");
    double video_seconds = 10;
    int video_samples = 2000;
    vid->add_option("--seconds", video_seconds, "receipt window")->check(CLI::Range(1.0, 600.0))->capture_default_str();
    vid->add_option("--samples", video_samples, "command round trips per block")->check(CLI::Range(10, 100000))->capture_default_str();
    auto* gw = app.add_subcommand("gateway", "handheld button press to ESC pulse through the gateway, against the serial link alone");
    int presses = 300;
    std::string gateway = TRITONZ_GATEWAY_BIN;
    gw->add_option("--samples", presses, "presses per path")->check(CLI::Range(10, 100000))->capture_default_str();
    gw->add_option("--gateway", gateway, "tritonz-gateway binary")->capture_default_str();
    gw->add_option("--propulsion", propulsion, "tritonz-propulsion binary")->capture_default_str();
    auto* sec = app.add_subcommand("secure", "command latency through propulsion with DDS Security, against plain");
    int secure_samples = 1000;
    sec->add_option("--samples", secure_samples, "round trips per path")->check(CLI::Range(10, 1000000))->capture_default_str();
    sec->add_option("--propulsion", propulsion, "tritonz-propulsion binary")->capture_default_str();
    auto* recorder = app.add_subcommand("recorder", "tritonz-recorder beside the demo stack: CPU against video, losses, command latency, play spacing");
    double recorder_seconds = 20;
    int recorder_samples = 1000;
    recorder->add_option("--seconds", recorder_seconds, "recording window for CPU and losses")->check(CLI::Range(2.0, 600.0))->capture_default_str();
    recorder->add_option("--samples", recorder_samples, "command round trips per block")->check(CLI::Range(10, 100000))->capture_default_str();
    auto* tether = app.add_subcommand("tether-pilot", "the topside half of tests/system/tether.sh: a steady pilot, timed arm/disarm, telemetry age");
    double tether_seconds = 60, tether_every = 3;
    tether->add_option("--seconds", tether_seconds, "how long")->check(CLI::Range(1.0, 7200.0))->capture_default_str();
    tether->add_option("--request-every", tether_every, "seconds between arm/disarm requests")->check(CLI::Range(0.5, 600.0))->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    try {
        if (recorder->parsed()) {
            return tritonz::bench::run_recorder_bench(recorder_seconds, recorder_samples,
                                                      {TRITONZ_RECORDER_BIN, TRITONZ_VIDEO_BIN, propulsion, TRITONZ_SENSING_BIN,
                                                       TRITONZ_SIM_BIN, TRITONZ_CLI_BIN, TRITONZ_DEPLOY_DIR});
        }
        if (sec->parsed()) {
            return tritonz::bench::run_secure_bench(secure_samples, propulsion);
        }
        if (tether->parsed()) {
            return tritonz::bench::run_tether_pilot(tether_seconds, tether_every);
        }
        if (vid->parsed()) {
            return tritonz::bench::run_video_bench(video_seconds, video_samples,
                                                   {TRITONZ_VIDEO_BIN, propulsion, TRITONZ_CLI_BIN, TRITONZ_DEPLOY_DIR});
        }
        if (gw->parsed()) {
            return tritonz::bench::run_gateway_bench(presses, gateway, propulsion, TRITONZ_DEPLOY_DIR);
        }
        return tritonz::bench::run_bench(samples, startups, "/proc/self/exe", propulsion);
    } catch (const std::exception& e) {
        std::cerr << "tritonz-bench: " << e.what() << "\n";
        return 1;
    }
}
