// tritonz-bench secure: the latency cost of DDS Security on the command path. Two propulsions at
// once, one plain and one with keys from `tritonz keys` (encrypted data, signed messages), each
// reached by a pilot participant of its own kind, measured turn about.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "bench_support.hpp"
#include "keys_maker.hpp"

namespace tritonz::bench {

using namespace std::chrono_literals;

int run_secure_bench(int samples, const std::string& propulsion) {
    const std::string plain_vehicle = fmt::format("plain{}", getpid());
    const std::string secure_vehicle = fmt::format("secure{}", getpid());
    const std::string log = "/tmp/tritonz-bench-" + std::to_string(getpid()) + ".log";
    const auto keys = std::filesystem::temp_directory_path() / fmt::format("tritonz-bench-keys-{}", getpid());
    cli::KeysRequest request;
    request.out_dir = keys.string();
    request.nodes = {"vehicle", "topside"};
    cli::make_keys(request);

    Participant plain(bench_options(plain_vehicle));
    DdsOptions secure_options = bench_options(secure_vehicle);
    secure_options.keys_dir = keys.string();
    secure_options.node = "topside";
    Participant secure(secure_options);

    setenv("TRITONZ_VEHICLE", plain_vehicle.c_str(), 1);
    const pid_t plain_prop = spawn({propulsion, "--backend", "sim", "--log-level", "warn"}, log);
    setenv("TRITONZ_VEHICLE", secure_vehicle.c_str(), 1);
    setenv("TRITONZ_KEYS", keys.c_str(), 1);
    const pid_t secure_prop = spawn({propulsion, "--backend", "sim", "--log-level", "warn"}, log);
    unsetenv("TRITONZ_KEYS");
    const auto cleanup = [&] {
        stop(plain_prop);
        stop(secure_prop);
        std::filesystem::remove_all(keys);
    };
    RoundTrip a(plain, topics::pilot_command, topics::propulsion_thrusters);
    RoundTrip b(secure, topics::pilot_command, topics::propulsion_thrusters);
    if (!a.wait_connected(15s) || !b.wait_connected(15s)) {
        cleanup();
        throw std::runtime_error("a propulsion never matched (log: " + log + ")");
    }
    for (auto [p, rt] : {std::pair{&plain, &a}, std::pair{&secure, &b}}) {
        if (const auto armed = arm_through(*p, *rt); !armed.ok()) {
            cleanup();
            throw std::runtime_error("a propulsion did not arm: " + armed.message + " (log: " + log + ")");
        }
    }
    const auto [plain_stats, secure_stats] = measure_interleaved(a, b, samples);
    cleanup();
    std::remove(log.c_str());
    std::cout << fmt::format("command latency through tritonz-propulsion, {} samples each (microseconds)\n", samples)
              << fmt::format("  {:<34} p50 {:8.1f}  p99 {:8.1f}  max {:8.1f}  lost {}\n", "plain", plain_stats.p50,
                             plain_stats.p99, plain_stats.max, plain_stats.lost)
              << fmt::format("  {:<34} p50 {:8.1f}  p99 {:8.1f}  max {:8.1f}  lost {}\n", "DDS Security (encrypt + sign)",
                             secure_stats.p50, secure_stats.p99, secure_stats.max, secure_stats.lost)
              << fmt::format("  ratio secure / plain: p50 {:.2f}, p99 {:.2f}  (no pass mark: the cost, measured)\n",
                             plain_stats.p50 > 0 ? secure_stats.p50 / plain_stats.p50 : 0,
                             plain_stats.p99 > 0 ? secure_stats.p99 / plain_stats.p99 : 0)
              << fmt::format("  p99 with security: {:.3f} ms  (the command target: < 2 ms)\n", secure_stats.p99 / 1000);
    return secure_stats.p99 < 2000 ? 0 : 3;
}

}  // namespace tritonz::bench
