#pragma once
// What the benchmarks share: starting and stopping the processes under test, and percentiles.
#include <sys/types.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tritonz/runtime/participant.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::bench {

// Starts a process with stdout and stderr appended to `log`. Throws std::runtime_error.
pid_t spawn(const std::vector<std::string>& args, const std::string& log);
// SIGINT, then waits for it.
void stop(pid_t pid);

struct Stats {
    double p50 = 0, p99 = 0, max = 0;
    std::size_t n = 0, lost = 0;
};
Stats summarise(std::vector<double> v, std::size_t lost);

// How a bench participant reaches the others: the default transports, or UDP only (the path a
// tether uses, where the RTPS guard works) with or without the guard.
struct Path {
    bool udp_only = false;
    bool guard = true;
};

DdsOptions bench_options(const std::string& vehicle, Path path = {});

using BenchClock = std::chrono::steady_clock;

// Sends commands one at a time and times each until an output carrying its seq comes back.
class RoundTrip {
public:
    template <class InSpec, class OutSpec>
    RoundTrip(Participant& p, const InSpec& in, const OutSpec& out) {
        WriterOptions o;
        o.ownership_strength = ownership_strength(msg::PILOT_SOURCE_TOPSIDE) + 60;  // outranks every pilot
        writer_ = p.make_writer(in, o);
        reader_ = p.make_reader(out, [this](const msg::ThrusterOutputs& o2) {
            {
                std::lock_guard lock(m_);
                ++received_;
                last_seq_ = std::max(last_seq_, o2.command_seq());
                arrived_ = BenchClock::now();
            }
            cv_.notify_all();
        });
        cmd_.gain(1.0f);
        cmd_.source(msg::PILOT_SOURCE_TEST);
    }

    bool wait_connected(Duration timeout) const {
        return writer_.wait_matched(timeout) && reader_.wait_matched(timeout);
    }

    // The latency of one command, or nullopt when nothing came back within `timeout`.
    std::optional<double> once(double surge, Duration timeout = std::chrono::milliseconds(200)) {
        cmd_.surge(static_cast<float>(surge));
        const auto sent = BenchClock::now();
        writer_.publish(cmd_);
        const std::uint32_t seq = writer_.last_seq();
        std::unique_lock lock(m_);
        if (!cv_.wait_for(lock, timeout, [&] { return last_seq_ >= seq; })) {
            return std::nullopt;
        }
        return std::chrono::duration<double, std::micro>(arrived_ - sent).count();
    }

    std::uint32_t last_seq() {
        std::lock_guard lock(m_);
        return last_seq_;
    }
    void publish(double surge) {
        cmd_.surge(static_cast<float>(surge));
        writer_.publish(cmd_);
    }
    void reset() {
        std::lock_guard lock(m_);
        last_seq_ = 0;
        received_ = 0;
    }
    std::uint64_t received() {
        std::lock_guard lock(m_);
        return received_;
    }

private:
    // State first, the reader last (its callback uses the state; see service_main.hpp).
    msg::PilotCommand cmd_;
    std::mutex m_;
    std::condition_variable cv_;
    std::uint32_t last_seq_ = 0;
    std::uint64_t received_ = 0;
    BenchClock::time_point arrived_;
    Writer<msg::PilotCommand> writer_;
    Reader<msg::ThrusterOutputs> reader_;
};

// A pilot at 50 Hz while nothing is measured, so propulsion stays armed and out of failsafe.
class KeepAlive {
public:
    explicit KeepAlive(RoundTrip& rt);
    ~KeepAlive();
    KeepAlive(const KeepAlive&) = delete;
    KeepAlive& operator=(const KeepAlive&) = delete;

private:
    std::atomic<bool> done_{false};
    std::thread thread_;
};

// CPU seconds (user + system) a process has used, from /proc/PID/stat.
double cpu_seconds(pid_t pid);
// The share of CPU time no process wanted over `window`, from /proc/stat.
double idle_share(Duration window);
// Command latency through propulsion, `samples` round trips 2 ms apart.
Stats measure_commands(RoundTrip& through, int samples);

// Arms propulsion: it needs live, centred input, which `through`'s own writer provides meanwhile.
RequestResult arm_through(Participant& p, RoundTrip& through);
// One round trip on each path in turn, so both see the same machine noise (bench_command.cpp).
std::pair<Stats, Stats> measure_interleaved(RoundTrip& a, RoundTrip& b, int samples);

// tritonz-bench secure (bench_secure.cpp).
int run_secure_bench(int samples, const std::string& propulsion);

// tritonz-bench gateway (bench_gateway.cpp).
int run_gateway_bench(int samples, const std::string& gateway, const std::string& propulsion, const std::string& deploy_dir);

// tritonz-bench video (bench_video.cpp).
struct VideoBenchBinaries {
    std::string video, propulsion, cli, deploy_dir;
};
int run_video_bench(double seconds, int samples, const VideoBenchBinaries& bins);

// tritonz-bench recorder (bench_recorder.cpp).
struct RecorderBenchBinaries {
    std::string recorder, video, propulsion, sensing, sim, cli, deploy_dir;
};
int run_recorder_bench(double seconds, int samples, const RecorderBenchBinaries& bins);

// tritonz-bench tether-pilot (bench_tether.cpp).
int run_tether_pilot(double seconds, double request_every_s);

}  // namespace tritonz::bench
