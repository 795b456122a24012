// tritonz-bench tether-pilot: the topside half of the tether measurement (tests/system/tether.sh
// runs the vehicle half in its own network namespace). A pilot tool that stays up, as teleop
// does: a steady 20 Hz centred stream, an arm or disarm request every few seconds, each timed
// until propulsion/status confirms it, and the age of propulsion/thrusters as it reaches the
// topside. Both namespaces share one kernel clock, so source stamps give true ages here.
#include <fmt/format.h>

#include <atomic>
#include <iostream>
#include <thread>

#include "bench_support.hpp"
#include "tritonz/common/shutdown.hpp"

namespace tritonz::bench {

namespace {
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

void print(const std::string& what, const Stats& s, std::size_t asked) {
    std::cout << fmt::format("tether-pilot: {:<9} {} of {} answered, p50 {:.0f} ms, p99 {:.0f} ms, max {:.0f} ms\n", what,
                             s.n, asked, s.p50, s.p99, s.max);
}
}  // namespace

int run_tether_pilot(double seconds, double request_every_s) {
    ShutdownSignal shutdown;
    DdsOptions o = DdsOptions::from_environment();
    o.participant_name = "tritonz-bench-tether";
    Participant p(o);
    PilotClient pilot(p, msg::PILOT_SOURCE_TOPSIDE, "tritonz-bench-tether");
    std::mutex m;
    std::vector<double> ages_ms;
    auto thrusters = p.make_reader(topics::propulsion_thrusters, [&](const msg::ThrusterOutputs&, const SampleMeta& meta) {
        std::lock_guard lock(m);
        ages_ms.push_back(static_cast<double>(meta.reception_stamp_ns - meta.source_stamp_ns) / 1e6);
    });
    std::atomic<bool> done{false};
    std::atomic<std::uint64_t> sent{0};
    std::thread stream([&] {
        auto next = Clock::now();
        while (!done) {
            pilot.send_neutral();
            ++sent;
            next += 50ms;
            std::this_thread::sleep_until(next);
        }
    });
    // A pilot tool arms once its own stream reaches propulsion, as teleop's operator would (with
    // DDS Security over a lossy link that can take most of kSecureBringUp).
    for (int i = 0; i < 600 && !shutdown.requested(); ++i) {
        const auto out = pilot.propulsion().outputs();
        if (out && out->command_seq() > 0 && pilot.propulsion().status()) break;
        std::this_thread::sleep_for(50ms);
    }
    std::this_thread::sleep_for(200ms);
    std::vector<double> arm_ms, disarm_ms;
    std::size_t arms = 0, disarms = 0;
    const auto start = Clock::now();
    bool arm_next = true;
    while (!shutdown.requested() && ms_since(start) < seconds * 1000) {
        const auto t0 = Clock::now();
        const auto r = arm_next ? pilot.arm(5s, &shutdown) : pilot.disarm(5s, &shutdown);
        (arm_next ? arms : disarms) += 1;
        if (r.ok()) {
            (arm_next ? arm_ms : disarm_ms).push_back(ms_since(t0));
        } else {
            std::cout << fmt::format("tether-pilot: {} at {:.1f} s not done: {}\n", arm_next ? "arm" : "disarm",
                                     ms_since(start) / 1000, r.message);
        }
        arm_next = !arm_next;
        std::this_thread::sleep_until(t0 + from_seconds(request_every_s));
    }
    done = true;
    stream.join();
    print("arm", summarise(arm_ms, arms - arm_ms.size()), arms);
    print("disarm", summarise(disarm_ms, disarms - disarm_ms.size()), disarms);
    std::vector<double> ages;
    {
        std::lock_guard lock(m);
        ages = ages_ms;
    }
    const auto a = summarise(ages, 0);
    std::cout << fmt::format("tether-pilot: telemetry {} samples of propulsion/thrusters, age p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms\n",
                             a.n, a.p50, a.p99, a.max);
    std::cout << fmt::format("tether-pilot: sent {} pilot commands\n", sent.load());
    return 0;
}

}  // namespace tritonz::bench
