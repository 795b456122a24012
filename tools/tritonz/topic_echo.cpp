// tritonz topic echo TOPIC: prints samples as they arrive, as text or JSON lines.
#include <iostream>
#include <mutex>

#include "context.hpp"

namespace tritonz::cli {

namespace {

struct EchoOptions {
    std::string topic;
    bool json = false;
    bool once = false;
    long count = 0;
    double timeout_s = 0;
    double max_rate_hz = 0;
};

int run_echo(Context& ctx, const EchoOptions& o) {
    const AnyTopic* topic = topic_or_explain(ctx, o.topic);
    if (topic == nullptr) {
        return 1;
    }
    const long wanted = o.once ? 1 : o.count;
    std::mutex out_mutex;
    long printed = 0;
    SteadyClock clock;
    TimePoint last_print{0};
    const Duration min_gap = o.max_rate_hz > 0 ? from_seconds(1.0 / o.max_rate_hz) : Duration{0};
    Participant participant(ctx.dds);
    auto sub = topic->subscribe(participant, o.json ? SampleFormat::Json : SampleFormat::Text,
                                [&](const std::string& rendered, const auto&) {
                                    std::lock_guard lock(out_mutex);
                                    if (wanted > 0 && printed >= wanted) {
                                        return;
                                    }
                                    const TimePoint now = clock.now();
                                    if (printed > 0 && now - last_print < min_gap) {
                                        return;  // throttled for reading, not lost on the wire
                                    }
                                    last_print = now;
                                    if (o.json) {
                                        std::cout << rendered << "\n";
                                    } else {
                                        std::cout << rendered << "---\n";
                                    }
                                    std::cout.flush();
                                    if (++printed == wanted) {
                                        ctx.shutdown->request();
                                    }
                                });
    if (o.timeout_s > 0) {
        const bool stopped = ctx.shutdown->wait_for(from_seconds(o.timeout_s));
        // Asked before taking out_mutex: the sample callback holds the reader's lock and then
        // takes out_mutex (the other order deadlocks, as status --once once did).
        const bool no_writer = sub->matched_writers() == 0;
        std::lock_guard lock(out_mutex);
        if (!stopped && printed == 0) {
            if (no_writer) {
                return fail(ctx, "no writer of '" + o.topic + "' seen within " + fmt::format("{}", o.timeout_s) +
                                     " s on domain " + std::to_string(ctx.dds.domain) + ", vehicle '" + ctx.dds.vehicle + "'");
            }
            return fail(ctx, "a writer of '" + o.topic + "' is there but sent nothing within " +
                                 fmt::format("{}", o.timeout_s) + " s");
        }
    }
    while (!ctx.shutdown->wait_for(std::chrono::seconds(1))) {
    }
    return 0;
}

}  // namespace

void add_topic_echo(CLI::App& topic, Context& ctx) {
    auto o = std::make_shared<EchoOptions>();
    auto* cmd = topic.add_subcommand("echo", "print samples of a topic as they arrive");
    cmd->add_option("topic", o->topic, "topic name, e.g. sim/ground_truth")->required()->check(checks::not_an_option());
    cmd->add_flag("--json", o->json, "one JSON object per line");
    cmd->add_flag("--once", o->once, "exit after the first sample");
    cmd->add_option("--count", o->count, "exit after this many samples")->check(checks::at_least(1L));
    cmd->add_option("--timeout", o->timeout_s, "fail when no sample arrives within this many seconds")
        ->check(checks::positive());
    cmd->add_option("--max-rate", o->max_rate_hz, "print at most this many samples per second")
        ->check(checks::positive());
    cmd->callback([&ctx, o] { ctx.exit_code = run_echo(ctx, *o); });
}

}  // namespace tritonz::cli
