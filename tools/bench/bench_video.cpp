// tritonz-bench video: the real tritonz-video (sim scene, 640x480, 30 fps) on loopback. Capture
// to DDS receipt (the bench's participant is UDP-only, so frames cross the loopback interface as
// they would a tether), frames per second delivered, encode time, the video process's CPU share;
// capture to displayed in a headless Chromium through `tritonz web`; and the command latency of
// the propulsion benchmark again while video fills its flow controller's byte budget (received by
// a viewer process, and then inside the bench), against the same measurement without video in the
// same run, in alternating blocks.
#include <signal.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include "bench_support.hpp"
#include "cdp_browser.hpp"
#include "tritonz/runtime/latest.hpp"
#include "video_receiver.hpp"

namespace tritonz::bench {

namespace {

using namespace std::chrono_literals;

struct ReceiptFigures {
    Stats latency_ms;
    double fps = 0;
    std::uint32_t lost = 0;
    double cpu_pct = 0;
    double encode_ms = 0;
    double bytes_per_s = 0;
};

// Frames as the bench's own receiver gets them, over `window`.
ReceiptFigures measure_receipt(const cli::VideoReceiver& rx, const Latest<msg::VideoSetting>& setting, pid_t video,
                               Duration window) {
    ReceiptFigures r;
    std::vector<double> lat;
    std::vector<double> encode;
    std::uint64_t last = 0;
    std::optional<std::uint32_t> first_seq, last_seq;
    std::uint64_t bytes = 0;
    const double cpu0 = cpu_seconds(video);
    const auto t0 = BenchClock::now();
    auto next_setting = t0;
    while (BenchClock::now() - t0 < window) {
        const auto f = rx.wait_newer(last, 200ms);
        if (BenchClock::now() >= next_setting) {
            if (const auto s = setting.value(); s && s->encode_ms() > 0) {
                encode.push_back(s->encode_ms());
            }
            next_setting += 1s;
        }
        if (!f) {
            continue;
        }
        last = f->receipt_ns;
        lat.push_back((static_cast<double>(f->receipt_ns) - static_cast<double>(f->capture_ns)) / 1e6);
        if (last_seq && f->seq > *last_seq + 1) {
            r.lost += f->seq - *last_seq - 1;
        }
        first_seq = first_seq.value_or(f->seq);
        last_seq = f->seq;
        bytes += f->jpeg.size();
    }
    const double elapsed = std::chrono::duration<double>(BenchClock::now() - t0).count();
    r.cpu_pct = 100.0 * (cpu_seconds(video) - cpu0) / elapsed;
    r.fps = static_cast<double>(lat.size()) / elapsed;
    r.bytes_per_s = static_cast<double>(bytes) / elapsed;
    r.latency_ms = summarise(lat, r.lost);
    if (!encode.empty()) {
        std::sort(encode.begin(), encode.end());
        r.encode_ms = encode[encode.size() / 2];
    }
    return r;
}

struct BrowserFigures {
    bool ran = false;
    std::string why_not;
    double p50_ms = 0, p99_ms = 0, fps = 0;
};

// The page's own figures: capture stamp to the frame drawn on its canvas.
BrowserFigures measure_browser(const std::string& cli, const std::string& log, int port) {
    BrowserFigures b;
    const std::string profile = fmt::format("/tmp/tritonz-bench-chromium-{}", getpid());
    std::filesystem::create_directories(profile);
    const pid_t web = spawn({cli, "web", "--port", std::to_string(port)}, log);
    try {
        std::this_thread::sleep_for(1s);
        browser::CdpBrowser chrome(profile);
        chrome.open(fmt::format("http://127.0.0.1:{}/", port));
        if (!chrome.wait_true("window.tritonz && window.tritonz.frames > 60", 20s)) {
            throw std::runtime_error("the page drew no video within 20 s");
        }
        const auto before = chrome.eval("window.tritonz.frames");
        const auto t0 = BenchClock::now();
        std::this_thread::sleep_for(5s);
        const auto after = chrome.eval("window.tritonz.frames");
        const double elapsed = std::chrono::duration<double>(BenchClock::now() - t0).count();
        const auto stats = chrome.eval(
            "(() => { const l = window.tritonz.latenciesMs.slice(-150).sort((a, b) => a - b);"
            " return l[l.length >> 1] + ' ' + l[Math.floor(l.length * 0.99)]; })()");
        if (!before || !after || !stats) {
            throw std::runtime_error("the page did not answer");
        }
        b.fps = (std::stod(*after) - std::stod(*before)) / elapsed;
        std::sscanf(stats->c_str(), "\"%lf %lf\"", &b.p50_ms, &b.p99_ms);
        b.ran = true;
    } catch (const std::exception& e) {
        b.why_not = e.what();
    }
    stop(web);
    std::filesystem::remove_all(profile);
    return b;
}

}  // namespace

int run_video_bench(double seconds, int samples, const VideoBenchBinaries& bins) {
    // tritonz-video runs at cpu_policy idle (the shipped config): on a machine whose CPUs are all
    // busy it gets next to no time, by design, and every figure would measure the other load.
    if (const double idle = idle_share(1s); idle < 0.2) {
        std::cout << fmt::format("video: not measured: the CPUs were {:.0f} % idle over 1 s; tritonz-video runs at "
                                 "cpu_policy idle and would get no time beside this load (run it on a quiet machine)\n"
                                 "TARGETS MISSED\n",
                                 100.0 * idle);
        return 3;
    }
    const std::string vehicle = fmt::format("benchv{}", getpid());
    const std::string log = "/tmp/tritonz-bench-" + std::to_string(getpid()) + ".log";
    setenv("TRITONZ_VEHICLE", vehicle.c_str(), 1);
    Participant p(bench_options(vehicle, Path{true, true}));
    const std::string shipped = bins.deploy_dir + "/config/video.yaml";

    // 1. Receipt over UDP loopback, the shipped setting.
    ReceiptFigures receipt;
    BrowserFigures page;
    {
        cli::VideoReceiver rx(p, "tritonz-bench");
        Latest<msg::VideoSetting> setting(p, topics::video_setting);
        const pid_t video = spawn({bins.video, "--config", shipped, "--log-level", "warn"}, log);
        if (!rx.wait_newer(0, 10s)) {
            stop(video);
            throw std::runtime_error("no frame from tritonz-video within 10 s (log: " + log + ")");
        }
        std::this_thread::sleep_for(2s);  // warm-up
        receipt = measure_receipt(rx, setting, video, from_seconds(seconds));
        // 2. The browser, through tritonz web, with the same video running.
        page = measure_browser(bins.cli, log, 20000 + getpid() % 20000);
        stop(video);
    }

    // 3. Commands through propulsion without video, with video filling its budget, without again.
    const pid_t prop = spawn({bins.propulsion, "--backend", "sim", "--log-level", "warn"}, log);
    RoundTrip through(p, topics::pilot_command, topics::propulsion_thrusters);
    if (!through.wait_connected(10s)) {
        stop(prop);
        throw std::runtime_error("tritonz-propulsion never matched (log: " + log + ")");
    }
    if (const auto armed = arm_through(p, through); !armed.ok()) {
        stop(prop);
        throw std::runtime_error("tritonz-propulsion did not arm: " + armed.message + " (log: " + log + ")");
    }
    const Stats before = measure_commands(through, samples);
    // The stream at quality 95 is larger than this budget, and adaptation is off: the flow
    // controller sends its full budget every 100 ms for as long as it runs.
    const std::string full = fmt::format("/tmp/tritonz-bench-video-{}.yaml", getpid());
    {
        std::ifstream in(shipped);
        std::ofstream out(full);
        for (std::string line; std::getline(in, line);) {
            if (line.rfind("jpeg_quality:", 0) == 0) {
                line = "jpeg_quality: 95";
            } else if (line.rfind("budget_bytes_per_s:", 0) == 0) {
                line = "budget_bytes_per_s: 500000";
            } else if (line.find("step_down_pct:") != std::string::npos) {
                line = "  step_down_pct: 100";
            }
            out << line << "\n";
        }
    }
    // Video with its budget full, received (a) by a viewer in a process of its own (`tritonz
    // topic hz video/frame`), as the web server or a recorder is on the topside, (b) by the
    // commanding participant itself, whose threads then share the bench process with the timing.
    Latest<msg::VideoSetting> full_setting(p, topics::video_setting);
    const auto with_video = [&](bool in_process, double& bytes_per_s) {
        std::optional<cli::VideoReceiver> rx;
        pid_t viewer = 0;
        pid_t video = 0;
        {
            KeepAlive alive(through);
            video = spawn({bins.video, "--config", full, "--log-level", "warn"}, log);
            if (in_process) {
                rx.emplace(p, "tritonz-bench");
                rx->wait_newer(0, 10s);
            } else {
                viewer = spawn({bins.cli, "topic", "hz", "video/frame", "--duration", "600"}, log);
            }
            std::this_thread::sleep_for(3s);
        }
        const Stats s = measure_commands(through, samples);
        const auto setting = full_setting.value();
        bytes_per_s = setting ? setting->sent_bytes_per_s() : 0;  // the service's own count of the last second
        KeepAlive alive(through);
        if (viewer > 0) {
            stop(viewer);
        }
        rx.reset();
        stop(video);
        return s;
    };
    // The p99 of one block of a few seconds is set by one or two scheduler stalls on a shared
    // machine (one run here: 190 us, then 1.4 ms with video, then 214 us without again), so blocks
    // with and without video alternate and the ratio is of the medians of their p99s. Seven with
    // video: with three, one bad block moved the median; with five, two did (one run in seven).
    constexpr int kRounds = 7;
    double video_bytes_per_s = 0, shared_bytes_per_s = 0;
    std::vector<Stats> without{before}, with;
    for (int round = 0; round < kRounds; ++round) {
        with.push_back(with_video(false, video_bytes_per_s));
        without.push_back(measure_commands(through, samples));
    }
    const Stats shared = with_video(true, shared_bytes_per_s);
    stop(prop);
    std::remove(log.c_str());
    std::remove(full.c_str());

    const auto median_of = [](const std::vector<Stats>& blocks, double Stats::*field) {
        std::vector<double> v;
        for (const auto& b : blocks) {
            v.push_back(b.*field);
        }
        std::sort(v.begin(), v.end());
        return v.size() % 2 == 1 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
    };
    const auto blocks_p99 = [](const std::vector<Stats>& blocks) {
        std::string out;
        std::size_t lost = 0;
        for (const auto& b : blocks) {
            out += fmt::format(" {:.0f}", b.p99);
            lost += b.lost;
        }
        return fmt::format("(p99 of each block:{}; lost {})", out, lost);
    };
    const double base_p99 = median_of(without, &Stats::p99);
    const double video_p99 = median_of(with, &Stats::p99);
    const double p99_ratio = base_p99 > 0 ? video_p99 / base_p99 : 0;
    (void)shared_bytes_per_s;
    std::cout << fmt::format("video, 640x480 at 30 fps, quality 80, sim scene, {:.0f} s on UDP loopback\n", seconds)
              << fmt::format("  capture to DDS receipt  p50 {:6.2f} ms  p99 {:6.2f} ms  max {:6.2f} ms  (target p50 < 30 ms)\n",
                             receipt.latency_ms.p50, receipt.latency_ms.p99, receipt.latency_ms.max)
              << fmt::format("  delivered {:.1f} fps, {} lost  (target >= 29 fps); {:.0f} kB/s\n", receipt.fps, receipt.lost,
                             receipt.bytes_per_s / 1e3)
              << fmt::format("  encode {:.2f} ms per frame (median); tritonz-video CPU {:.1f} % of one core\n",
                             receipt.encode_ms, receipt.cpu_pct);
    if (page.ran) {
        std::cout << fmt::format("  capture to drawn in headless Chromium (tritonz web)  p50 {:6.1f} ms  p99 {:6.1f} ms  "
                                 "{:.1f} fps  (target p50 < 60 ms)\n",
                                 page.p50_ms, page.p99_ms, page.fps);
    } else {
        std::cout << "  browser figures: not measured: " << page.why_not << "\n";
    }
    std::cout << fmt::format("  anchors: BlueOS UDP H.264 about 128 ms; an RTSP pipeline on a Pi 4 about 34 ms\n")
              << fmt::format("command latency through tritonz-propulsion, blocks of {} samples, alternating (microseconds, "
                             "medians over the blocks)\n",
                             samples)
              << fmt::format("  {:<34} p50 {:8.1f}  p99 {:8.1f}  {}\n", "without video", median_of(without, &Stats::p50),
                             base_p99, blocks_p99(without))
              << fmt::format("  {:<34} p50 {:8.1f}  p99 {:8.1f}  {}\n",
                             fmt::format("video at its budget ({:.0f} kB/s) to a viewer", video_bytes_per_s / 1e3),
                             median_of(with, &Stats::p50), video_p99, blocks_p99(with))
              << fmt::format("  {:<34} p50 {:8.1f}  p99 {:8.1f}  lost {}  (one block, no target: see docs/benchmarks.md)\n",
                             "  same, received in the bench", shared.p50, shared.p99, shared.lost)
              << fmt::format("  ratio of median p99s, with video / without: {:.2f}  (target <= 2)\n", p99_ratio);
    const bool ok = receipt.latency_ms.p50 < 30 && receipt.fps >= 29 && page.ran && page.p50_ms < 60 && p99_ratio <= 2.0;
    std::cout << (ok ? "all targets met\n" : "TARGETS MISSED\n");
    return ok ? 0 : 3;
}

}  // namespace tritonz::bench
