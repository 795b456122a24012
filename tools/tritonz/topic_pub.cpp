// tritonz topic pub TOPIC VALUES: publishes one sample, or a stream at --rate.

#include <cmath>
#include <iostream>

#include "context.hpp"
#include "tritonz/runtime/message_codec.hpp"

namespace tritonz::cli {

namespace {

struct PubOptions {
    std::string topic;
    std::string values;
    double rate_hz = 0;
    long count = 0;
    double duration_s = 0;
    double wait_s = 2.0;
    bool unchecked = false;
    bool as_vehicle = false;
    bool quiet = false;
    long strength = -1;
};

int run_pub(Context& ctx, const PubOptions& o) {
    const AnyTopic* topic = topic_or_explain(ctx, o.topic);
    if (topic == nullptr) {
        return 1;
    }
    // Until DDS Security enforces who may write what, the CLI is the guard: a vehicle-only topic
    // written from here would drive the thrusters around propulsion, or fool the pilot.
    if (topic->writers() == Writers::Vehicle) {
        if (!o.as_vehicle) {
            return fail(ctx, "'" + o.topic + "' is written only by vehicle services; a sample from here would " +
                                 "act on the vehicle around them. Give --as-vehicle to publish it anyway (tests, fault injection)");
        }
        std::cerr << "tritonz: warning: publishing vehicle-only topic '" << o.topic
                  << "' (--as-vehicle): readers will take it for the vehicle's own\n";
    }
    // Values and options are checked before DDS starts, so a typo costs no discovery time.
    if (o.rate_hz <= 0 && (o.count > 0 || o.duration_s > 0)) {
        return usage_fail(ctx, "--count and --duration go with --rate: without it one sample is sent");
    }
    topic->render_values(o.values, !o.unchecked);
    if (topic->name() == topics::pilot_command.name && !o.quiet) {
        msg::PilotCommand c;
        apply_yaml(o.values, c, topic->type_name(), false);
        if (c.gain() == 0.0f && (c.surge() != 0.0f || c.sway() != 0.0f || c.heave() != 0.0f || c.yaw() != 0.0f)) {
            std::cerr << "tritonz: warning: this pilot command has gain 0, so it asks for no thrust; add 'gain: 1'\n";
        }
    }
    WriterOptions wopts;
    if (o.strength >= 0) {
        wopts.ownership_strength = static_cast<std::uint32_t>(o.strength);
    }
    Participant participant(ctx.dds);
    auto pub = topic->publication(participant, o.values, !o.unchecked, wopts);

    // Give discovery a moment so a single sample is not sent into the void.
    SteadyClock clock;
    if (!pub->wait_matched(from_seconds(o.wait_s), ctx.shutdown) && !o.quiet) {
        std::cerr << "tritonz: warning: no reader of '" << o.topic << "' seen within " << o.wait_s
                  << " s; publishing anyway\n";
    }
    if (!o.quiet) {
        std::cout << "publishing " << topic->type_name() << " on " << o.topic
                  << (o.rate_hz > 0 ? fmt::format(" at {} Hz", o.rate_hz) : std::string(" once")) << ":\n"
                  << pub->text();
        std::cout.flush();
    }

    if (o.rate_hz <= 0) {
        if (!pub->publish()) {
            return fail(ctx, "DDS refused the sample for '" + o.topic + "'");
        }
        // Reliable topics: wait until the readers acknowledged it, so exiting loses nothing.
        if (!pub->wait_acknowledged(std::chrono::seconds(2)) && pub->matched_readers() > 0) {
            return fail(ctx, "the sample on '" + o.topic + "' was not acknowledged by its readers within 2 s");
        }
        return 0;
    }

    const Duration period = from_seconds(1.0 / o.rate_hz);
    const TimePoint start = clock.now();
    TimePoint next = start;
    long sent = 0;
    while (!ctx.shutdown->requested()) {
        if (!pub->publish()) {
            return fail(ctx, "DDS refused the sample for '" + o.topic + "'");
        }
        ++sent;
        if (o.count > 0 && sent >= o.count) {
            break;
        }
        if (o.duration_s > 0 && to_seconds(clock.now() - start) >= o.duration_s) {
            break;
        }
        next += period;
        ctx.shutdown->wait_for(next - clock.now());
    }
    if (!o.quiet) {
        std::cout << "published " << sent << " samples\n";
    }
    return 0;
}

}  // namespace

void add_topic_pub(CLI::App& topic, Context& ctx) {
    auto o = std::make_shared<PubOptions>();
    auto* cmd = topic.add_subcommand("pub", "publish a sample built from YAML values, e.g. '{surge: 0.5}'");
    cmd->add_option("topic", o->topic, "topic name")->required()->check(checks::not_an_option());
    cmd->add_option("values", o->values, "fields to set, as YAML: '{surge: 0.5, source: TOPSIDE}'; unset fields are 0");
    cmd->add_option("--rate", o->rate_hz, "publish repeatedly at this rate (Hz) until Ctrl-C, --count or --duration")
        ->check(checks::in_range(0.01, 10000.0));
    cmd->add_option("--count", o->count, "with --rate: stop after this many samples")->check(checks::at_least(1L));
    cmd->add_option("--duration", o->duration_s, "with --rate: stop after this many seconds")->check(checks::positive());
    cmd->add_option("--wait", o->wait_s, "seconds to wait for a reader before the first sample")
        ->check(checks::in_range(0.0, 60.0))->capture_default_str();
    cmd->add_option("--strength", o->strength, "ownership strength of this writer (command topics)")
        ->check(checks::in_range(0L, 2147483647L));
    cmd->add_flag("--unchecked", o->unchecked, "send out-of-range values as given (fault injection)");
    cmd->add_flag("--as-vehicle", o->as_vehicle,
                  "allow a topic only vehicle services write (thrusters, status, telemetry): tests and fault injection");
    cmd->add_flag("--quiet", o->quiet, "print nothing but errors");
    cmd->callback([&ctx, o] { ctx.exit_code = run_pub(ctx, *o); });
}

}  // namespace tritonz::cli
