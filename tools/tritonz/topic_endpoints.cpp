#include "topic_endpoints.hpp"

#include <algorithm>
#include <map>

#include "tritonz/runtime/topic_registry.hpp"

namespace tritonz::cli {

void print_topic(std::ostream& out, const std::string& name, const TopicEndpoints& seen, bool verbose) {
    const std::string type = !seen.writers.empty()   ? seen.writers.begin()->second.type
                             : !seen.readers.empty() ? seen.readers.begin()->second.type
                                                     : "-";
    out << name << "  " << type << "  writers: " << seen.writers.size() << "  readers: " << seen.readers.size()
        << (find_topic(name) ? "" : "  (not a TritonZ topic)") << "\n";
    // Endpoints with the same QoS are folded into one line with a count.
    auto fold = [verbose](const std::map<std::string, EndpointInfo>& endpoints) {
        std::map<std::string, int> by_qos;
        for (const auto& [guid, e] : endpoints) {
            // Verbose (topic info): one line per process, named as its participant announced itself.
            by_qos[verbose ? "'" + (e.process.empty() ? std::string("?") : e.process) + "' " + e.qos + " " + e.type : e.qos]++;
        }
        return by_qos;
    };
    for (const auto& [q, n] : fold(seen.writers)) {
        out << "    writer x" << n << ": " << q << "\n";
    }
    for (const auto& [q, n] : fold(seen.readers)) {
        out << "    reader x" << n << ": " << q << "\n";
    }
}

TopicEndpoints of_vehicle(const TopicEndpoints& seen, const std::string& vehicle) {
    const std::string partition = "tritonz/" + vehicle;
    auto keep = [&](const std::map<std::string, EndpointInfo>& in) {
        std::map<std::string, EndpointInfo> out;
        for (const auto& [guid, e] : in) {
            if (std::find(e.partitions.begin(), e.partitions.end(), partition) != e.partitions.end()) {
                out.emplace(guid, e);
            }
        }
        return out;
    };
    return {keep(seen.writers), keep(seen.readers)};
}

}  // namespace tritonz::cli
