#include "tritonz/runtime/discovery.hpp"

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <mutex>
#include <sstream>

namespace tritonz {

namespace {

using namespace eprosima::fastdds::dds;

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

std::vector<std::string> partition_names(const PartitionQosPolicy& part) {
    std::vector<std::string> out;
    for (const auto& n : part.names()) {
        out.push_back(n);
    }
    return out;
}

std::string guid_text(const eprosima::fastrtps::rtps::GUID_t& guid) {
    std::ostringstream os;
    os << guid;
    return os.str();
}

}  // namespace

class DiscoveryMonitor::Listener : public DomainParticipantListener {
public:
    void on_participant_discovery(DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
        std::lock_guard lock(mutex_);
        names_[info.info.m_guid.guidPrefix] = info.info.m_participantName.to_string();
    }

    void on_publisher_discovery(DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
        const auto& q = info.info.m_qos;
        record(info.info, &TopicEndpoints::writers,
               info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER,
               describe(q.m_reliability, q.m_durability, q.m_ownership, q.m_partition, q.m_deadline, q.m_liveliness,
                        static_cast<long>(q.m_ownershipStrength.value)));
    }

    void on_subscriber_discovery(DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
        const auto& q = info.info.m_qos;
        record(info.info, &TopicEndpoints::readers,
               info.status == eprosima::fastrtps::rtps::ReaderDiscoveryInfo::REMOVED_READER,
               describe(q.m_reliability, q.m_durability, q.m_ownership, q.m_partition, q.m_deadline, q.m_liveliness, -1));
    }

    std::map<std::string, TopicEndpoints> snapshot() const {
        std::lock_guard lock(mutex_);
        return topics_;
    }

private:
    // Writer and reader proxies have the same fields for what we keep.
    template <class ProxyData>
    void record(const ProxyData& d, std::map<std::string, EndpointInfo> TopicEndpoints::*side, bool removed,
                std::string qos) {
        std::lock_guard lock(mutex_);
        auto& seen = topics_[d.topicName().to_string()].*side;
        if (removed) {
            seen.erase(guid_text(d.guid()));
            return;
        }
        const auto name = names_.find(d.guid().guidPrefix);
        seen[guid_text(d.guid())] = {d.typeName().to_string(), std::move(qos), partition_names(d.m_qos.m_partition),
                                     name == names_.end() ? std::string() : name->second};
    }

    mutable std::mutex mutex_;
    std::map<std::string, TopicEndpoints> topics_;
    std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> names_;  // participants, as announced
};

DiscoveryMonitor::DiscoveryMonitor(DdsOptions options)
    : listener_(std::make_unique<Listener>()),
      participant_(std::make_unique<Participant>(std::move(options), listener_.get())) {}

DiscoveryMonitor::~DiscoveryMonitor() { participant_.reset(); }

std::map<std::string, TopicEndpoints> DiscoveryMonitor::topics() const { return listener_->snapshot(); }

}  // namespace tritonz
