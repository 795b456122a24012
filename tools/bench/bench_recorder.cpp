// tritonz-bench recorder: tritonz-recorder beside the demo stack (simulator, propulsion, sensing
// and the video, 640x480 at 30 fps, about 0.8 MB/s). Its CPU against the video service's; the
// samples it lost, counted against each single-writer topic's sequence numbers; the command
// latency through propulsion without and with it, in alternating blocks; and `tritonz play` of
// its file: each played sample's spacing from the one before against the recorded spacing.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <thread>

#include "bench_support.hpp"
#include "tritonz/recording/mcap.hpp"
#include "tritonz/runtime/topic_registry.hpp"

namespace tritonz::bench {

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// Samples lost in a recording: per single-writer topic, the recorded count against the span of
// the writer's sequence numbers.
struct Losses {
    std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> per_topic;  // count, span
    std::uint64_t lost = 0;
    std::uint64_t messages = 0;
    std::uint64_t bytes = 0;
    double seconds = 0;
};

Losses count_losses(const std::vector<std::string>& files) {
    static const char* const single_writer[] = {"propulsion/thrusters", "propulsion/status", "sensing/attitude",
                                                "sensing/depth",        "sensing/battery",   "video/frame",
                                                "video/setting",        "sim/ground_truth",  "sim/navigation"};
    Losses out;
    std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> seq_range;  // min, max
    std::uint64_t first = 0, last = 0;
    for (const auto& f : files) {
        auto reader = recording::Reader::open_file(f);
        const auto& s = reader.summary();
        out.bytes += s.file_bytes;
        first = first == 0 ? s.statistics.message_start_time : std::min(first, s.statistics.message_start_time);
        last = std::max(last, s.statistics.message_end_time);
        reader.for_each_message([&](const recording::Channel& c, const recording::Message& m) {
            ++out.messages;
            if (std::find(std::begin(single_writer), std::end(single_writer), c.topic) == std::end(single_writer)) {
                return true;
            }
            const AnyTopic* t = find_topic(c.topic);
            for (const auto& [k, v] : t->decode_fields(m.data)) {
                if (k == "hdr.seq") {
                    const std::uint64_t seq = std::stoull(v);
                    auto& r = seq_range.try_emplace(c.topic, seq, seq).first->second;
                    r.first = std::min(r.first, seq);
                    r.second = std::max(r.second, seq);
                    ++out.per_topic[c.topic].first;
                    break;
                }
            }
            return true;
        });
    }
    for (auto& [topic, counts] : out.per_topic) {
        const auto& r = seq_range[topic];
        counts.second = r.second - r.first + 1;
        out.lost += counts.second > counts.first ? counts.second - counts.first : 0;
    }
    out.seconds = static_cast<double>(last - first) / 1e9;
    return out;
}

std::vector<std::string> dives_in(const std::string& dir) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().extension() == ".mcap") {
            files.push_back(e.path().string());
        }
    }
    std::sort(files.begin(), files.end());
    return files;
}

// Plays `file` into vehicle `into` and returns |played gap - recorded gap| in ms for each
// propulsion/thrusters sample that arrived right after its recorded predecessor.
std::vector<double> play_spacing(const std::string& cli, const std::string& file, const std::string& into, const std::string& log) {
    std::map<std::uint32_t, std::uint64_t> recorded;  // seq -> log time
    {
        auto reader = recording::Reader::open_file(file);
        const AnyTopic* t = find_topic("propulsion/thrusters");
        reader.for_each_message([&](const recording::Channel& c, const recording::Message& m) {
            if (c.topic == "propulsion/thrusters") {
                for (const auto& [k, v] : t->decode_fields(m.data)) {
                    if (k == "hdr.seq") {
                        recorded[static_cast<std::uint32_t>(std::stoul(v))] = m.log_time;
                        break;
                    }
                }
            }
            return true;
        });
    }
    std::mutex m;
    std::vector<std::pair<std::uint32_t, BenchClock::time_point>> arrivals;
    Participant p(bench_options(into));
    auto reader = p.make_reader(topics::propulsion_thrusters, [&](const msg::ThrusterOutputs& o) {
        std::lock_guard lock(m);
        arrivals.emplace_back(o.hdr().seq(), BenchClock::now());
    });
    const pid_t player = spawn({cli, "play", file, "--vehicle", into}, log);
    int status = 0;
    waitpid(player, &status, 0);
    std::this_thread::sleep_for(200ms);
    reader.reset();
    std::vector<double> errors_ms;
    for (std::size_t i = 1; i < arrivals.size(); ++i) {
        const auto [seq, at] = arrivals[i];
        const auto [prev_seq, prev_at] = arrivals[i - 1];
        const auto a = recorded.find(prev_seq);
        const auto b = recorded.find(seq);
        if (a == recorded.end() || b == recorded.end() || std::next(a) != b) {
            continue;  // not consecutive in the recording
        }
        const double played = std::chrono::duration<double, std::milli>(at - prev_at).count();
        const double original = static_cast<double>(b->second - a->second) / 1e6;
        errors_ms.push_back(std::abs(played - original));
    }
    return errors_ms;
}

}  // namespace

int run_recorder_bench(double seconds, int samples, const RecorderBenchBinaries& bins) {
    // tritonz-video runs at cpu_policy idle (the shipped config): on a busy machine it gets next to
    // no time by design, and the ratio against it would measure the other load.
    if (const double idle = idle_share(1s); idle < 0.2) {
        std::cout << fmt::format("recorder: not measured: the CPUs were {:.0f} % idle over 1 s; the video it is set "
                                 "against runs at cpu_policy idle (run it on a quiet machine)\nTARGETS MISSED\n",
                                 100.0 * idle);
        return 3;
    }
    const std::string vehicle = fmt::format("benchr{}", getpid());
    const std::string log = "/tmp/tritonz-bench-" + std::to_string(getpid()) + ".log";
    const std::string work = "/tmp/tritonz-bench-recorder-" + std::to_string(getpid());
    fs::create_directories(work);
    setenv("TRITONZ_VEHICLE", vehicle.c_str(), 1);
    Participant p(bench_options(vehicle));
    std::vector<pid_t> stack;
    stack.push_back(spawn({bins.sim, "--log-level", "warn"}, log));
    stack.push_back(spawn({bins.propulsion, "--backend", "sim", "--log-level", "warn"}, log));
    stack.push_back(spawn({bins.sensing, "--log-level", "warn"}, log));
    const pid_t video = spawn({bins.video, "--config", bins.deploy_dir + "/config/video.yaml", "--log-level", "warn"}, log);
    stack.push_back(video);
    const auto stop_all = [&] {
        for (auto it = stack.rbegin(); it != stack.rend(); ++it) {
            stop(*it);
        }
    };
    RoundTrip through(p, topics::pilot_command, topics::propulsion_thrusters);
    if (!through.wait_connected(10s)) {
        stop_all();
        throw std::runtime_error("tritonz-propulsion never matched (log: " + log + ")");
    }
    if (const auto armed = arm_through(p, through); !armed.ok()) {
        stop_all();
        throw std::runtime_error("tritonz-propulsion did not arm: " + armed.message + " (log: " + log + ")");
    }
    int run = 0;
    const auto start_recorder = [&](std::string& dir) {
        dir = work + "/run" + std::to_string(run++);
        return spawn({bins.recorder, "--directory", dir, "--log-level", "warn"}, log);
    };
    {
        KeepAlive alive(through);
        std::this_thread::sleep_for(3s);  // the stack warms up
    }
    // 1. CPU and losses over `seconds` of recording.
    std::string dir;
    double recorder_cpu = 0, video_cpu = 0;
    {
        KeepAlive alive(through);
        const pid_t rec = start_recorder(dir);
        std::this_thread::sleep_for(2s);  // discovery and the first files
        const double r0 = cpu_seconds(rec), v0 = cpu_seconds(video);
        std::this_thread::sleep_for(from_seconds(seconds));
        recorder_cpu = (cpu_seconds(rec) - r0) / seconds * 100.0;
        video_cpu = (cpu_seconds(video) - v0) / seconds * 100.0;
        stop(rec);
    }
    const auto files = dives_in(dir);
    const Losses losses = count_losses(files);

    // 2. Commands without and with the recorder, alternating blocks (see bench_video.cpp: the p99
    // of one block is one or two scheduler stalls; the ratio is of the medians of the blocks' p99s).
    constexpr int kRounds = 5;
    std::vector<Stats> without, with;
    for (int round = 0; round < kRounds; ++round) {
        without.push_back(measure_commands(through, samples));
        pid_t rec = 0;
        {
            KeepAlive alive(through);
            std::string d;
            rec = start_recorder(d);
            std::this_thread::sleep_for(2s);
        }
        with.push_back(measure_commands(through, samples));
        KeepAlive alive(through);
        stop(rec);
    }
    without.push_back(measure_commands(through, samples));

    // 3. Play the first recording into a vehicle of its own, the stack still running beside it.
    std::vector<double> spacing;
    if (!files.empty()) {
        spacing = play_spacing(bins.cli, files.front(), vehicle + "p", log);
    }
    stop_all();
    std::remove(log.c_str());
    std::error_code ec;
    fs::remove_all(work, ec);

    const auto median_p99 = [](const std::vector<Stats>& blocks) {
        std::vector<double> v;
        for (const auto& b : blocks) {
            v.push_back(b.p99);
        }
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    const auto blocks = [](const std::vector<Stats>& bs) {
        std::string out;
        for (const auto& b : bs) {
            out += fmt::format(" {:.0f}", b.p99);
        }
        return out;
    };
    const double cpu_ratio = video_cpu > 0 ? recorder_cpu / video_cpu : 0;
    const double base = median_p99(without), rec = median_p99(with);
    const double p99_ratio = base > 0 ? rec / base : 0;
    const Stats play = summarise(spacing, 0);
    std::cout << fmt::format("recorder beside the demo stack (sim, propulsion, sensing, video 640x480 at 30 fps), {:.0f} s\n", seconds)
              << fmt::format("  recorded {} messages, {:.2f} MB in {} file(s): {:.0f} kB/s\n", losses.messages,
                             static_cast<double>(losses.bytes) / 1e6, files.size(),
                             losses.seconds > 0 ? static_cast<double>(losses.bytes) / 1e3 / losses.seconds : 0.0);
    for (const auto& [topic, counts] : losses.per_topic) {
        std::cout << fmt::format("    {:<22} {:>6} of {:>6} published\n", topic, counts.first, counts.second);
    }
    std::cout << fmt::format("  lost {} samples (target 0)\n", losses.lost)
              << fmt::format("  CPU: recorder {:.1f} %, video {:.1f} % of one core: ratio {:.2f} (target <= 0.25)\n",
                             recorder_cpu, video_cpu, cpu_ratio)
              << fmt::format("command latency through tritonz-propulsion, {} blocks of {} samples each way, alternating (us)\n",
                             kRounds, samples)
              << fmt::format("  without the recorder  median of p99s {:7.0f}  (p99 of each block:{})\n", base, blocks(without))
              << fmt::format("  with the recorder     median of p99s {:7.0f}  (p99 of each block:{})\n", rec, blocks(with))
              << fmt::format("  ratio {:.2f} (target <= 1.2)\n", p99_ratio)
              << fmt::format("tritonz play of the recording: |played - recorded| spacing of propulsion/thrusters, {} gaps\n", play.n)
              << fmt::format("  p50 {:.3f} ms  p99 {:.3f} ms  max {:.3f} ms  (target p99 <= 2 ms)\n", play.p50, play.p99, play.max);
    const bool ok = losses.lost == 0 && cpu_ratio <= 0.25 && p99_ratio <= 1.2 && play.n > 100 && play.p99 <= 2.0;
    std::cout << (ok ? "all targets met\n" : "TARGETS MISSED\n");
    return ok ? 0 : 3;
}

}  // namespace tritonz::bench
