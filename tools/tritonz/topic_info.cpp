// tritonz topic info TOPIC: what the contract says of one topic (type, QoS class, who may write
// it) and what discovery sees of it (writers and readers with QoS and partitions, every vehicle).
#include <iostream>

#include "context.hpp"
#include "topic_endpoints.hpp"

namespace tritonz::cli {

namespace {

int run_info(Context& ctx, std::string name, double wait_s) {
    if (!name.empty() && name.front() == '/') {
        name.erase(0, 1);
    }
    const AnyTopic* contract = find_topic(name);
    if (contract != nullptr) {
        std::cout << name << "\n  type: " << contract->type_name() << "\n  QoS class: " << profile_stem(contract->qos())
                  << " (profiles " << profile_stem(contract->qos()) << "_writer / _reader)\n  written by: "
                  << (contract->writers() == Writers::Vehicle ? "vehicle services" : "pilot tools") << "\n";
    }
    DiscoveryMonitor discovery(ctx.dds);
    ctx.shutdown->wait_for(from_seconds(wait_s));
    const auto topics = discovery.topics();
    const auto it = topics.find(name);
    if (it == topics.end() || (it->second.writers.empty() && it->second.readers.empty())) {
        if (contract == nullptr) {
            topic_or_explain(ctx, name);  // says which names exist
            return 1;
        }
        std::cout << "  no writer or reader seen on domain " << ctx.dds.domain << " within " << wait_s << " s\n";
        return 0;
    }
    print_topic(std::cout, name, it->second, true);
    return 0;
}

}  // namespace

void add_topic_info(CLI::App& topic, Context& ctx) {
    auto* cmd = topic.add_subcommand("info", "one topic: type, QoS class, and its writers and readers with QoS and partitions");
    auto name = std::make_shared<std::string>();
    auto wait_s = std::make_shared<double>(2.0);
    cmd->add_option("topic", *name, "topic name, e.g. propulsion/status")->required()->check(checks::not_an_option());
    cmd->add_option("--wait", *wait_s, "seconds to listen for discovery")->check(checks::in_range(0.1, 60.0))->capture_default_str();
    cmd->callback([&ctx, name, wait_s] { ctx.exit_code = run_info(ctx, *name, *wait_s); });
}

}  // namespace tritonz::cli
