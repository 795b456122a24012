// tritonz topic list: every topic seen in the domain, with types, endpoints and their QoS.
#include <iostream>
#include <map>

#include "context.hpp"
#include "tritonz/runtime/discovery.hpp"

namespace tritonz::cli {

namespace {

int run_list(Context& ctx, double wait_s, bool verbose) {
    DiscoveryMonitor discovery(ctx.dds);
    ctx.shutdown->wait_for(from_seconds(wait_s));
    const auto topics = discovery.topics();

    std::size_t shown = 0;
    for (const auto& [name, seen] : topics) {
        if (seen.writers.empty() && seen.readers.empty()) {
            continue;
        }
        ++shown;
        std::string type = !seen.writers.empty() ? seen.writers.begin()->second.type : seen.readers.begin()->second.type;
        std::cout << name << "  " << type << "  writers: " << seen.writers.size() << "  readers: " << seen.readers.size()
                  << (find_topic(name) ? "" : "  (not a TritonZ topic)") << "\n";
        // Endpoints with the same QoS are folded into one line with a count.
        std::map<std::string, int> writer_qos;
        std::map<std::string, int> reader_qos;
        for (const auto& [guid, e] : seen.writers) {
            writer_qos[verbose ? e.qos + " " + e.type : e.qos]++;
        }
        for (const auto& [guid, e] : seen.readers) {
            reader_qos[verbose ? e.qos + " " + e.type : e.qos]++;
        }
        for (const auto& [q, n] : writer_qos) {
            std::cout << "    writer x" << n << ": " << q << "\n";
        }
        for (const auto& [q, n] : reader_qos) {
            std::cout << "    reader x" << n << ": " << q << "\n";
        }
    }
    if (shown == 0) {
        return fail(ctx, "no topics seen on domain " + std::to_string(ctx.dds.domain) + " within " + fmt::format("{}", wait_s) + " s");
    }
    return 0;
}

}  // namespace

void add_topic_list(CLI::App& topic, Context& ctx) {
    auto* cmd = topic.add_subcommand("list", "topics seen in the domain, with types, writers, readers and QoS");
    auto wait_s = std::make_shared<double>(2.0);
    auto verbose = std::make_shared<bool>(false);
    cmd->add_option("--wait", *wait_s, "seconds to listen for discovery")->check(CLI::Range(0.1, 60.0))->capture_default_str();
    cmd->add_flag("--verbose", *verbose, "show the type of every endpoint");
    cmd->callback([&ctx, wait_s, verbose] { ctx.exit_code = run_list(ctx, *wait_s, *verbose); });
}

}  // namespace tritonz::cli
