// tritonz gripper open|close|stop|set P [--speed S]: drives the gripper as a pilot would hold a
// button: the command is repeated at 20 Hz until the gripper has arrived (or stalled on an
// object), then released; the gripper then holds where it is. Exit 1 when no gripper answers or
// it does not arrive within --timeout.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <thread>

#include "context.hpp"
#include "tritonz/runtime/latest.hpp"
#include "tritonz/runtime/message_codec.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::cli {

namespace {

struct GripperOptions {
    std::string action;
    float position = 0;
    float speed = 0;
    double timeout_s = 5;
    bool json = false;
};

std::string describe(const msg::GripperState& s) {
    return fmt::format("position {:.2f} (target {:.2f}), {} us{}{}{}", s.position(), s.target(), s.pwm_us(),
                       s.stalled() ? ", stalled: holding an object" : "", s.at_end_stop() ? ", at an end stop" : "",
                       s.moving() ? ", moving" : "");
}

int run_gripper(Context& ctx, const GripperOptions& o) {
    msg::GripperAction action = msg::GRIPPER_ACTION_STOP;
    if (o.action == "open") action = msg::GRIPPER_ACTION_OPEN;
    if (o.action == "close") action = msg::GRIPPER_ACTION_CLOSE;
    if (o.action == "set") action = msg::GRIPPER_ACTION_POSITION;
    Participant p(ctx.dds);
    GripperClient gripper(p, msg::PILOT_SOURCE_TOPSIDE);
    Latest<msg::GripperState> state(p, topics::manipulation_state);
    const float wanted = action == msg::GRIPPER_ACTION_OPEN ? 1.0f : action == msg::GRIPPER_ACTION_CLOSE ? 0.0f : o.position;
    const auto start = std::chrono::steady_clock::now();
    const auto deadline = start + from_seconds(o.timeout_s);
    // Arrived: the gripper took this command (its target is ours) and stands still there, or
    // stalled on the way closed. Open and close arrive at the end stop as manipulation judges it
    // (its end_tolerance), so the state printed says "at an end stop" as the next one will: the
    // jaws measured 0.0225 with the ramp already at 0 are still settling.
    const auto arrived = [&](const msg::GripperState& s) {
        if (action == msg::GRIPPER_ACTION_STOP) {
            return !s.moving();
        }
        const bool ours = std::abs(s.target() - wanted) < 0.01f;
        if (!ours || s.moving()) {
            return false;
        }
        if (s.stalled()) {
            return true;
        }
        return action == msg::GRIPPER_ACTION_POSITION ? std::abs(s.position() - wanted) < 0.03f : s.at_end_stop();
    };
    std::optional<msg::GripperState> last;
    int sent = 0;
    while (!ctx.shutdown->requested() && std::chrono::steady_clock::now() < deadline) {
        gripper.send(action, wanted, o.speed);
        ++sent;
        last = state.value();
        const auto age = state.age();
        if (last && age && *age < std::chrono::milliseconds(200) && sent > 2 && arrived(*last)) {
            std::cout << (o.json ? to_json(*last) : describe(*last)) << "\n";
            return 0;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!last) {
        return fail(ctx, fmt::format("no gripper answered within {} s on domain {}, vehicle '{}' (tritonz-manipulation not running?)",
                                     o.timeout_s, ctx.dds.domain, ctx.dds.vehicle));
    }
    return fail(ctx, fmt::format("gripper did not arrive within {} s: {}", o.timeout_s, describe(*last)));
}

}  // namespace

void add_gripper(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<GripperOptions>();
    auto* cmd = app.add_subcommand("gripper", "open, close, stop or set the gripper (held until it arrives)");
    cmd->add_option("action", o->action, "open | close | stop | set")
        ->required()
        ->check(checks::one_of({"open", "close", "stop", "set"}));
    cmd->add_option("position", o->position, "with set: 0 closed .. 1 open")->check(checks::in_range(0.0, 1.0));
    cmd->add_option("--speed", o->speed, "fraction of the configured speed limit (0: the limit)")->check(checks::in_range(0.0, 1.0));
    cmd->add_option("--timeout", o->timeout_s, "give up after this many seconds")->capture_default_str()->check(checks::in_range(0.5, 60.0));
    cmd->add_flag("--json", o->json, "print the final manipulation/state as JSON");
    cmd->callback([&ctx, o, cmd] {
        if (o->action == "set" && cmd->count("position") == 0) {
            fail(ctx, "gripper set needs a position: 0 closed .. 1 open");
            return;
        }
        ctx.exit_code = run_gripper(ctx, *o);
    });
}

}  // namespace tritonz::cli
