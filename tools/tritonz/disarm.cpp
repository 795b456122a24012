// tritonz disarm: all thrusters to neutral, now.
#include <iostream>

#include "pilot_link.hpp"

namespace tritonz::cli {

void add_disarm(CLI::App& app, Context& ctx) {
    auto timeout_s = std::make_shared<double>(3.0);
    auto* cmd = app.add_subcommand("disarm", "disarm the thrusters: neutral on every output");
    cmd->add_option("--timeout", *timeout_s, "seconds to wait for propulsion's answer")->capture_default_str();
    cmd->callback([&ctx, timeout_s] {
        Participant p(ctx.dds);
        PropulsionView view(p);
        const auto r = request_arming(p, view, msg::ARM_ACTION_DISARM, "tritonz-cli", from_seconds(*timeout_s), *ctx.shutdown);
        if (!r.ok) {
            fail(ctx, "disarm " + r.message);
            return;
        }
        std::cout << r.message << "\n";
    });
}

}  // namespace tritonz::cli
