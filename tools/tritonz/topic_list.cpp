// tritonz topic list: every topic seen in the domain, with types, endpoints and their QoS.
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <chrono>
#include <iomanip>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "context.hpp"

namespace tritonz::cli {

namespace {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;

struct Endpoint {
    std::string type;
    std::string qos;
};

struct TopicSeen {
    std::map<GUID_t, Endpoint> writers;
    std::map<GUID_t, Endpoint> readers;
};

std::string describe(const ReliabilityQosPolicy& rel, const DurabilityQosPolicy& dur, const OwnershipQosPolicy& own,
                     const PartitionQosPolicy& part, const DeadlineQosPolicy& deadline, const LivelinessQosPolicy& live,
                     long strength) {
    std::ostringstream os;
    os << (rel.kind == RELIABLE_RELIABILITY_QOS ? "RELIABLE" : "BEST_EFFORT");
    switch (dur.kind) {
        case VOLATILE_DURABILITY_QOS: os << " VOLATILE"; break;
        case TRANSIENT_LOCAL_DURABILITY_QOS: os << " TRANSIENT_LOCAL"; break;
        case TRANSIENT_DURABILITY_QOS: os << " TRANSIENT"; break;
        case PERSISTENT_DURABILITY_QOS: os << " PERSISTENT"; break;
    }
    if (own.kind == EXCLUSIVE_OWNERSHIP_QOS) {
        os << " EXCLUSIVE";
        if (strength >= 0) {
            os << "(" << strength << ")";
        }
    }
    if (deadline.period != eprosima::fastrtps::c_TimeInfinite) {
        os << " deadline=" << deadline.period.to_ns() / 1000000 << "ms";
    }
    if (live.lease_duration != eprosima::fastrtps::c_TimeInfinite) {
        os << " lease=" << live.lease_duration.to_ns() / 1000000 << "ms";
    }
    std::string parts;
    for (const auto& n : part.names()) {
        parts += (parts.empty() ? "" : ",") + n;
    }
    os << " [" << (parts.empty() ? "no partition" : parts) << "]";
    return os.str();
}

class DiscoveryCollector : public DomainParticipantListener {
public:
    void on_publisher_discovery(DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
        const auto& d = info.info;
        std::lock_guard lock(mutex_);
        auto& seen = topics_[d.topicName().to_string()].writers;
        if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
            seen.erase(d.guid());
            return;
        }
        const auto& q = d.m_qos;
        seen[d.guid()] = {d.typeName().to_string(),
                          describe(q.m_reliability, q.m_durability, q.m_ownership, q.m_partition, q.m_deadline,
                                   q.m_liveliness, static_cast<long>(q.m_ownershipStrength.value))};
    }

    void on_subscriber_discovery(DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
        const auto& d = info.info;
        std::lock_guard lock(mutex_);
        auto& seen = topics_[d.topicName().to_string()].readers;
        if (info.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::REMOVED_READER) {
            seen.erase(d.guid());
            return;
        }
        const auto& q = d.m_qos;
        seen[d.guid()] = {d.typeName().to_string(),
                          describe(q.m_reliability, q.m_durability, q.m_ownership, q.m_partition, q.m_deadline,
                                   q.m_liveliness, -1)};
    }

    std::map<std::string, TopicSeen> snapshot() {
        std::lock_guard lock(mutex_);
        return topics_;
    }

private:
    std::mutex mutex_;
    std::map<std::string, TopicSeen> topics_;
};

int run_list(Context& ctx, double wait_s, bool verbose) {
    DiscoveryCollector collector;
    Participant participant(ctx.dds, &collector);
    ctx.shutdown->wait_for(from_seconds(wait_s));
    const auto topics = collector.snapshot();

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
        std::cout << "no topics seen on domain " << ctx.dds.domain << " within " << wait_s << " s\n";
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
