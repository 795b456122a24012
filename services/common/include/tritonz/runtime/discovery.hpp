#pragma once
// What discovery has seen in the domain: every topic's writers and readers with their type and
// QoS, whatever their partition or vendor. Tools read this; nothing outside services/common
// touches Fast DDS's RTPS discovery types.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {

struct EndpointInfo {
    std::string type;
    std::string qos;  // one line: reliability, durability, ownership(strength), deadline, lease, [partitions]
    std::vector<std::string> partitions;
    std::string process;  // its participant's name ("tritonz-teleop"), "" when not announced
};

struct TopicEndpoints {
    std::map<std::string, EndpointInfo> writers;  // by endpoint GUID
    std::map<std::string, EndpointInfo> readers;
};

class DiscoveryMonitor {
public:
    // Joins the domain of `options` with its own participant and records what it discovers.
    explicit DiscoveryMonitor(DdsOptions options);
    ~DiscoveryMonitor();
    DiscoveryMonitor(const DiscoveryMonitor&) = delete;
    DiscoveryMonitor& operator=(const DiscoveryMonitor&) = delete;

    std::map<std::string, TopicEndpoints> topics() const;

private:
    class Listener;
    std::unique_ptr<Listener> listener_;
    std::unique_ptr<Participant> participant_;  // after the listener: destroyed before it
};

}  // namespace tritonz
