// tritonz topic list: every topic seen in the domain, with types, endpoints and their QoS.
#include <iostream>

#include "context.hpp"
#include "topic_endpoints.hpp"

namespace tritonz::cli {

namespace {

int run_list(Context& ctx, double wait_s, bool verbose, bool vehicle_only) {
    DiscoveryMonitor discovery(ctx.dds);
    ctx.shutdown->wait_for(from_seconds(wait_s));
    std::size_t shown = 0;
    for (const auto& [name, all] : discovery.topics()) {
        const TopicEndpoints seen = vehicle_only ? of_vehicle(all, ctx.dds.vehicle) : all;
        if (seen.writers.empty() && seen.readers.empty()) {
            continue;
        }
        ++shown;
        print_topic(std::cout, name, seen, verbose);
    }
    if (shown == 0) {
        return fail(ctx, "no topics seen on domain " + std::to_string(ctx.dds.domain) +
                             (vehicle_only ? " for vehicle '" + ctx.dds.vehicle + "'" : std::string()) + " within " +
                             fmt::format("{}", wait_s) + " s");
    }
    return 0;
}

}  // namespace

void add_topic_list(CLI::App& topic, Context& ctx) {
    auto* cmd = topic.add_subcommand("list", "topics seen in the domain, with types, writers, readers and QoS");
    auto wait_s = std::make_shared<double>(2.0);
    auto verbose = std::make_shared<bool>(false);
    auto vehicle_only = std::make_shared<bool>(false);
    cmd->add_option("--wait", *wait_s, "seconds to listen for discovery")->check(checks::in_range(0.1, 60.0))->capture_default_str();
    cmd->add_flag("--verbose", *verbose, "show the type of every endpoint");
    cmd->add_flag("--vehicle-only", *vehicle_only, "only endpoints of this vehicle (--vehicle / TRITONZ_VEHICLE)");
    cmd->callback([&ctx, wait_s, verbose, vehicle_only] { ctx.exit_code = run_list(ctx, *wait_s, *verbose, *vehicle_only); });
}

}  // namespace tritonz::cli
