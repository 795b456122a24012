// libFuzzer target over the RTPS guard, with Fast DDS behind it.
//
// Every input goes through RtpsGuardTransport::receive, the path of every received datagram in
// the services, and what the guard lets through is parsed by a real Fast DDS 2.9 participant's
// receiver. So the fuzzer finds two kinds of bug: the guard's own (under ASan and UBSan), and a
// malformed datagram the guard passes that crashes or aborts Fast DDS: each such finding becomes
// a new check in rtps_guard.cpp and a unit test. Seeds: tests/fuzz/corpus (recorded traffic).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/TransportReceiverInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include "tritonz/runtime/rtps_guard_transport.hpp"

namespace {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;

class CapturingGuardTransport;
std::atomic<rtps::TransportReceiverInterface*> g_receiver{nullptr};
CapturingGuardTransport* g_transport = nullptr;
Locator_t g_local;
Locator_t g_remote;

// The product transport, which also remembers one receiver Fast DDS gave it.
class CapturingGuardTransport : public tritonz::RtpsGuardTransport {
public:
    using RtpsGuardTransport::RtpsGuardTransport;
    void receive(rtps::TransportReceiverInterface* next, const eprosima::fastrtps::rtps::octet* data,
                 std::uint32_t size, const Locator_t& local, const Locator_t& remote) override {
        if (g_receiver.load() == nullptr) {
            g_local = local;
            g_remote = remote;
            g_transport = this;
            g_receiver.store(next);
        }
        RtpsGuardTransport::receive(next, data, size, local, remote);
    }
};

class CapturingDescriptor : public tritonz::RtpsGuardTransportDescriptor {
public:
    using RtpsGuardTransportDescriptor::RtpsGuardTransportDescriptor;
    rtps::TransportInterface* create_transport() const override { return new CapturingGuardTransport(*this); }
};

// A type that takes any payload as bytes, named like a TritonZ type, so the harness's readers
// match the writers announced in the recorded SEDP datagrams.
class RawType : public eprosima::fastdds::dds::TopicDataType {
public:
    explicit RawType(const char* name) {
        setName(name);
        m_typeSize = 4096;
        m_isGetKeyDefined = false;
    }
    bool serialize(void*, eprosima::fastrtps::rtps::SerializedPayload_t*) override { return false; }
    bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
        static_cast<std::vector<std::uint8_t>*>(data)->assign(payload->data, payload->data + payload->length);
        return true;
    }
    std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
        return [] { return 0u; };
    }
    void* createData() override { return new std::vector<std::uint8_t>(); }
    void deleteData(void* data) override { delete static_cast<std::vector<std::uint8_t>*>(data); }
    bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

// Readers like propulsion's, in the recorded vehicle's partition: a command reader (best effort,
// exclusive ownership: the kind whose assertion a DATA from ENTITYID_UNKNOWN tripped), a request
// reader (reliable) and a state reader (reliable, transient local).
void add_vehicle_readers(eprosima::fastdds::dds::DomainParticipant* participant) {
    using namespace eprosima::fastdds::dds;
    SubscriberQos sqos = SUBSCRIBER_QOS_DEFAULT;
    sqos.partition().push_back("tritonz/corpus");
    Subscriber* sub = participant->create_subscriber(sqos);
    struct Spec {
        const char* topic;
        const char* type;
        bool reliable;
        bool exclusive;
        bool transient_local;
    };
    for (const Spec& spec : {Spec{"pilot/command", "tritonz::msg::PilotCommand", false, true, false},
                             Spec{"propulsion/arm", "tritonz::msg::ArmRequest", true, false, false},
                             Spec{"propulsion/status", "tritonz::msg::PropulsionStatus", true, false, true}}) {
        TypeSupport type(new RawType(spec.type));
        type.register_type(participant);
        Topic* topic = participant->create_topic(spec.topic, spec.type, TOPIC_QOS_DEFAULT);
        DataReaderQos rqos = DATAREADER_QOS_DEFAULT;
        rqos.reliability().kind = spec.reliable ? RELIABLE_RELIABILITY_QOS : BEST_EFFORT_RELIABILITY_QOS;
        rqos.ownership().kind = spec.exclusive ? EXCLUSIVE_OWNERSHIP_QOS : SHARED_OWNERSHIP_QOS;
        rqos.durability().kind = spec.transient_local ? TRANSIENT_LOCAL_DURABILITY_QOS : VOLATILE_DURABILITY_QOS;
        rqos.history().kind = KEEP_LAST_HISTORY_QOS;
        rqos.history().depth = 1;
        if (topic == nullptr || sub->create_datareader(topic, rqos) == nullptr) {
            std::fprintf(stderr, "rtps_guard_fuzz: cannot create the %s reader\n", spec.topic);
            std::exit(1);
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    using namespace eprosima::fastdds::dds;
    Log::SetVerbosity(Log::Error);
    DomainParticipantQos qos;
    qos.name("tritonz-rtps-fuzz");
    // Loopback only: discovery of fuzzed participants must not send datagrams anywhere else.
    auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    auto guard = std::make_shared<CapturingDescriptor>(udp);
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports.push_back(guard);
    const char* domain_env = std::getenv("TRITONZ_DOMAIN");
    const int domain = domain_env != nullptr ? std::atoi(domain_env) : 60;
    auto* participant = DomainParticipantFactory::get_instance()->create_participant(domain, qos);
    if (participant == nullptr) {
        std::fprintf(stderr, "rtps_guard_fuzz: cannot create a participant on domain %d\n", domain);
        std::exit(1);
    }
    add_vehicle_readers(participant);
    // Its own SPDP announcements come back over multicast loopback and hand us a receiver.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (g_receiver.load() == nullptr && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (g_receiver.load() == nullptr) {
        std::fprintf(stderr, "rtps_guard_fuzz: the participant received nothing in 10 s (no multicast loopback?)\n");
        std::exit(1);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size > 65500) return 0;  // larger than any UDP datagram
    // What a secure participant's guard adds (the harness's participant runs without keys).
    // And the tether profile's: the announcement parser behind its bring-up copies.
    if (tritonz::check_rtps_datagram(data, size).ok()) {
        (void)tritonz::check_protected_only(data, size);
        if (tritonz::announces_participant(data, size)) (void)tritonz::announced_participant(data, size);
        (void)tritonz::handshake_addressee(data, size);  // a handshake message's route, on the way out
    }
    g_transport->RtpsGuardTransport::receive(g_receiver.load(), data, static_cast<std::uint32_t>(size), g_local,
                                             g_remote);
    return 0;
}
