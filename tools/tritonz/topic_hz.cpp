// tritonz topic hz TOPIC: the rate at which samples arrive, and the spread of their spacing.
#include <algorithm>
#include <cmath>
#include <deque>
#include <iostream>
#include <mutex>

#include "context.hpp"

namespace tritonz::cli {

namespace {

struct HzOptions {
    std::string topic;
    std::size_t window = 100;
    double duration_s = 0;
    double timeout_s = 0;
};

int run_hz(Context& ctx, const HzOptions& o) {
    const AnyTopic* topic = topic_or_explain(ctx, o.topic);
    if (topic == nullptr) {
        return 1;
    }
    SteadyClock clock;
    std::mutex mutex;
    std::deque<TimePoint> arrivals;
    std::uint64_t total = 0;
    Participant participant(ctx.dds);
    auto sub = topic->subscribe(participant, SampleFormat::None, [&](const std::string&, const auto&) {
        std::lock_guard lock(mutex);
        arrivals.push_back(clock.now());
        ++total;
        while (arrivals.size() > o.window + 1) {
            arrivals.pop_front();
        }
    });

    const TimePoint start = clock.now();
    bool measured = false;
    while (!ctx.shutdown->wait_for(std::chrono::seconds(1))) {
        const double elapsed = to_seconds(clock.now() - start);
        const bool no_writer = sub->matched_writers() == 0;  // before `mutex`: the callback's lock order
        std::lock_guard lock(mutex);
        if (arrivals.size() < 2) {
            if (o.timeout_s > 0 && elapsed >= o.timeout_s) {
                return fail(ctx, (no_writer ? "no writer of '" : "too few samples of '") + o.topic +
                                     "' within " + fmt::format("{}", o.timeout_s) + " s to measure a rate");
            }
            std::cout << "waiting for samples of " << o.topic << " (" << total << " so far)\n";
        } else {
            measured = true;
            std::vector<double> gaps;
            for (std::size_t i = 1; i < arrivals.size(); ++i) {
                gaps.push_back(to_seconds(arrivals[i] - arrivals[i - 1]));
            }
            double mean = 0;
            for (double g : gaps) {
                mean += g;
            }
            mean /= static_cast<double>(gaps.size());
            double var = 0;
            for (double g : gaps) {
                var += (g - mean) * (g - mean);
            }
            const auto [mn, mx] = std::minmax_element(gaps.begin(), gaps.end());
            std::cout << fmt::format("rate: {:.2f} Hz  min: {:.2f} ms  max: {:.2f} ms  std dev: {:.2f} ms  window: {}\n",
                                     1.0 / mean, *mn * 1e3, *mx * 1e3, std::sqrt(var / static_cast<double>(gaps.size())) * 1e3,
                                     gaps.size());
        }
        std::cout.flush();
        if (o.duration_s > 0 && elapsed >= o.duration_s) {
            break;
        }
    }
    // Scripts must be able to tell "no samples" from a rate.
    if (!measured) {
        return fail(ctx, "no rate measured for '" + o.topic + "': " + std::to_string(total) + " samples");
    }
    return 0;
}

}  // namespace

void add_topic_hz(CLI::App& topic, Context& ctx) {
    auto o = std::make_shared<HzOptions>();
    auto* cmd = topic.add_subcommand("hz", "measure the rate of a topic");
    cmd->add_option("topic", o->topic, "topic name")->required()->check(checks::not_an_option());
    cmd->add_option("--window", o->window, "samples the rate is computed over")->check(checks::in_range(2, 100000))->capture_default_str();
    cmd->add_option("--duration", o->duration_s, "stop after this many seconds")->check(checks::positive());
    cmd->add_option("--timeout", o->timeout_s, "fail when no rate can be measured within this many seconds")
        ->check(checks::positive());
    cmd->callback([&ctx, o] { ctx.exit_code = run_hz(ctx, *o); });
}

}  // namespace tritonz::cli
