#include "request_verb.hpp"

#include <iostream>

namespace tritonz::cli {

CLI::App* add_request_verb(CLI::App& app, Context& ctx, const std::string& name, const std::string& description,
                           Request request) {
    auto timeout_s = std::make_shared<double>(3.0);
    auto* cmd = app.add_subcommand(name, description);
    cmd->add_option("--timeout", *timeout_s, "seconds to wait for propulsion's answer")
        ->check(CLI::Range(0.1, 600.0))
        ->capture_default_str();
    cmd->callback([&ctx, timeout_s, name, request] {
        Participant p(ctx.dds);
        PilotClient pilot(p, msg::PILOT_SOURCE_TOPSIDE, "tritonz-cli");
        const auto r = request(pilot, from_seconds(*timeout_s), ctx.shutdown);
        if (!r.ok()) {
            fail(ctx, name + " " + r.message);
            return;
        }
        std::cout << r.message << "\n";
    });
    return cmd;
}

}  // namespace tritonz::cli
