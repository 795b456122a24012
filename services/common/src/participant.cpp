#include "tritonz/runtime/participant.hpp"

#include "tritonz/runtime/rtps_guard_transport.hpp"
#include "tritonz/runtime/security.hpp"
#include "tritonz/runtime/shipped_files.hpp"

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/builtin/data/ParticipantProxyData.h>
#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <typeinfo>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <fastrtps/utils/IPLocator.h>
#include <tinyxml2.h>

#include <arpa/inet.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>


namespace tritonz {

using namespace eprosima::fastdds::dds;

namespace {
constexpr const char* kVideoFlowController = "tritonz_video";
}

std::string_view profile_stem(QosClass c) {
    switch (c) {
        case QosClass::Command: return "command";
        case QosClass::Request: return "request";
        case QosClass::State: return "state";
        case QosClass::Telemetry: return "telemetry";
        case QosClass::Video: return "video";
        case QosClass::Health: return "health";
    }
    return "telemetry";
}

namespace {

constexpr const char* kParticipantProfile = "tritonz_participant";

// Collects what Fast DDS says while a profile file loads, so our one error line carries its reason.
class CollectingConsumer : public LogConsumer {
public:
    explicit CollectingConsumer(std::vector<std::string>* out) : out_(out) {}
    void Consume(const Log::Entry& entry) override {
        if (entry.kind == Log::Kind::Error) {
            out_->push_back(entry.message);
        }
    }

private:
    std::vector<std::string>* out_;
};

// Fast DDS's default discovery multicast group, which an explicit locator list replaces.
constexpr const char* kDiscoveryMulticast = "239.255.0.1";

// A UDPv4 locator with port 0 (Fast DDS fills in the domain's ports); `setting` names the
// variable in the error.
eprosima::fastrtps::rtps::Locator_t udpv4_locator(const std::string& address, const char* setting) {
    in_addr parsed{};
    if (::inet_pton(AF_INET, address.c_str(), &parsed) != 1) {
        throw DdsError(std::string(setting) + ": '" + address + "' is not an IPv4 address (give addresses, comma-separated)");
    }
    eprosima::fastrtps::rtps::Locator_t locator;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address);
    return locator;
}

// Unicast discovery to `peers`, on top of what the profile announces to. A profile without its
// own list keeps Fast DDS's default (multicast) and gains this host's loopback, since an explicit
// list replaces the default one.
void add_initial_peers(DomainParticipantQos& pqos, const std::vector<std::string>& peers) {
    if (peers.empty()) return;
    auto& list = pqos.wire_protocol().builtin.initialPeersList;
    if (list.empty()) {
        list.push_back(udpv4_locator(kDiscoveryMulticast, "TRITONZ_PEERS"));
        list.push_back(udpv4_locator("127.0.0.1", "TRITONZ_PEERS"));
    }
    for (const auto& host : peers) list.push_back(udpv4_locator(host, "TRITONZ_PEERS"));
}

// Discovery reaches this participant by unicast at exactly these addresses. The processes of this
// host still find it through 127.0.0.1: without an interface whitelist Fast DDS 2.9 binds its
// ports on every interface. Given a unicast list, Fast DDS drops its default multicast one (and
// with it, an empty initial peers list's announcements), so the default goes back in.
void set_own_addresses(DomainParticipantQos& pqos, const std::vector<std::string>& addresses) {
    if (addresses.empty()) return;
    auto& builtin = pqos.wire_protocol().builtin;
    builtin.metatrafficUnicastLocatorList.clear();
    for (const auto& address : addresses) {
        builtin.metatrafficUnicastLocatorList.push_back(udpv4_locator(address, "TRITONZ_ADDRESSES"));
    }
    if (builtin.metatrafficMulticastLocatorList.empty()) {
        builtin.metatrafficMulticastLocatorList.push_back(udpv4_locator(kDiscoveryMulticast, "TRITONZ_ADDRESSES"));
    }
}

// "a,,b" -> {"a", "b"}
std::vector<std::string> comma_list(std::string_view rest) {
    std::vector<std::string> out;
    while (!rest.empty()) {
        const auto comma = rest.find(',');
        const std::string_view item = rest.substr(0, comma);
        if (!item.empty()) out.emplace_back(item);
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
    return out;
}

std::mutex g_profiles_mutex;
std::set<std::string> g_loaded_profiles;

}  // namespace

std::string default_profiles_file() { return resolve_profiles_file("lan"); }

std::string resolve_profiles_file(const std::string& name_or_path) {
    if (name_or_path.find('/') != std::string::npos || name_or_path.ends_with(".xml")) {
        return name_or_path;
    }
    const std::string shipped = shipped_profile(name_or_path);
    if (!std::filesystem::exists(shipped)) {
        throw DdsError("unknown QoS profile '" + name_or_path + "': use lan, tether or the path of an XML file");
    }
    return shipped;
}

void dds_log_errors_only() { Log::SetVerbosity(Log::Error); }

DdsOptions DdsOptions::from_environment() { return from_environment(DdsOptions{}, nullptr); }

DdsOptions DdsOptions::from_environment(DdsOptions base, std::map<std::string, std::string>* set_by) {
    DdsOptions o = std::move(base);
    // Set and not empty; for the lists, set at all (empty: no peers, over what the base had).
    const auto given = [set_by](const char* var, const char* setting, bool empty_counts = false) -> const char* {
        const char* v = std::getenv(var);
        if (v == nullptr || (*v == '\0' && !empty_counts)) {
            return nullptr;
        }
        if (set_by != nullptr) {
            (*set_by)[setting] = var;
        }
        return v;
    };
    if (const char* d = given("TRITONZ_DOMAIN", "domain")) {
        char* end = nullptr;
        const long v = std::strtol(d, &end, 10);
        if (*end != '\0' || v < 0 || v > 232) {
            throw DdsError(std::string("TRITONZ_DOMAIN must be a domain id from 0 to 232, got '") + d + "'");
        }
        o.domain = static_cast<int>(v);
    }
    if (const char* v = given("TRITONZ_VEHICLE", "vehicle")) {
        o.vehicle = v;
    }
    if (const char* p = given("FASTDDS_DEFAULT_PROFILES_FILE", "profile")) {
        o.profiles_file = p;
    }
    if (const char* p = given("TRITONZ_PROFILE", "profile")) {
        o.profiles_file = p;
    }
    if (const char* k = given("TRITONZ_KEYS", "keys")) {
        o.keys_dir = k;
    }
    if (const char* n = given("TRITONZ_NODE", "node")) {
        o.node = n;
    }
    if (const char* p = given("TRITONZ_PEERS", "peers", true)) {
        o.peers = comma_list(p);
    }
    if (const char* a = given("TRITONZ_ADDRESSES", "addresses", true)) {
        o.addresses = comma_list(a);
    }
    return o;
}

void load_profiles(const std::string& path) {
    std::lock_guard lock(g_profiles_mutex);
    if (g_loaded_profiles.count(path) != 0) {
        return;
    }
    // Fast DDS would load FASTDDS_DEFAULT_PROFILES_FILE again by itself and only log a failure;
    // we load it explicitly, so a broken file stops the process with its reason.
    unsetenv("FASTDDS_DEFAULT_PROFILES_FILE");
    if (std::filesystem::is_directory(path)) {
        throw DdsError("QoS profiles file '" + path + "' is a directory, not a file");
    }
    if (!std::filesystem::exists(path)) {
        throw DdsError("QoS profiles file '" + path + "' does not exist");
    }
    if (std::ifstream probe(path); !probe) {
        throw DdsError("QoS profiles file '" + path + "' cannot be read: " + std::strerror(errno));
    }
    std::vector<std::string> messages;
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<CollectingConsumer>(&messages));
    const auto rc = DomainParticipantFactory::get_instance()->load_XML_profiles_file(path);
    Log::Flush();
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<StdoutErrConsumer>());
    if (rc != ReturnCode_t::RETCODE_OK) {
        // Fast DDS says "Error opening" for a file it can open but not parse: ask its parser why.
        tinyxml2::XMLDocument doc;
        if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
            throw DdsError("QoS profiles file '" + path + "' is not valid XML: " + doc.ErrorStr());
        }
        std::string reason = messages.empty() ? "not a valid Fast DDS XML profiles file" : messages.front();
        throw DdsError("QoS profiles file '" + path + "' cannot be loaded: " + reason);
    }
    DomainParticipantQos probe;
    if (DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(kParticipantProfile, probe) !=
        ReturnCode_t::RETCODE_OK) {
        throw DdsError("QoS profiles file '" + path + "' has no participant profile '" + kParticipantProfile + "'");
    }
    g_loaded_profiles.insert(path);
}

namespace detail {

// Every participant keeps what discovery says of remote writers (their participant's name and
// ownership strength), so that a reader can say whose sample it took; the one caller with a
// listener of its own (DiscoveryMonitor) gets every discovery callback passed on.
class Directory : public DomainParticipantListener {
public:
    Directory(DomainParticipantListener* user, bool secure) : user_(user), secure_(secure) {}

    void on_participant_discovery(DomainParticipant* p, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
        using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
        {
            std::lock_guard lock(mutex_);
            const auto& prefix = info.info.m_guid.guidPrefix;
            if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
                names_.erase(prefix);
                authentication_.erase(prefix);
            } else {
                names_[prefix] = info.info.m_participantName.to_string();
                // Announced before the handshake starts: with security on, it runs from here.
                authentication_.try_emplace(prefix, secure_ ? RemoteParticipant::Authentication::Running
                                                            : RemoteParticipant::Authentication::NotNeeded);
            }
        }
        if (user_ != nullptr) {
            user_->on_participant_discovery(p, std::move(info));
        }
    }

    void on_publisher_discovery(DomainParticipant* p, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
        {
            std::lock_guard lock(mutex_);
            const auto& guid = info.info.guid();
            const EntityId id = entity_id(InstanceHandle_t(guid));
            if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
                writers_.erase(id);
            } else {
                writers_[id] = {guid.guidPrefix, static_cast<std::uint32_t>(info.info.m_qos.m_ownershipStrength.value),
                                info.info.topicName().to_string()};
            }
        }
        if (user_ != nullptr) {
            user_->on_publisher_discovery(p, std::move(info));
        }
    }

    void onParticipantAuthentication(DomainParticipant* p,
                                     eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
        using S = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
        {
            std::lock_guard lock(mutex_);
            authentication_[info.guid.guidPrefix] = info.status == S::AUTHORIZED_PARTICIPANT
                                                        ? RemoteParticipant::Authentication::Done
                                                        : RemoteParticipant::Authentication::Failed;
        }
        if (user_ != nullptr) {
            user_->onParticipantAuthentication(p, std::move(info));
        }
    }

    std::vector<RemoteParticipant> participants(std::string_view only) const {
        std::lock_guard lock(mutex_);
        std::vector<RemoteParticipant> out;
        for (const auto& [prefix, name] : names_) {
            if (!only.empty() && name != only) {
                continue;
            }
            const auto a = authentication_.find(prefix);
            out.push_back({name, a == authentication_.end() ? RemoteParticipant::Authentication::NotNeeded : a->second});
        }
        return out;
    }

    void on_subscriber_discovery(DomainParticipant* p, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
        if (user_ != nullptr) {
            user_->on_subscriber_discovery(p, std::move(info));
        }
    }

    std::optional<RemoteWriter> writer(const EntityId& id) const {
        std::lock_guard lock(mutex_);
        const auto it = writers_.find(id);
        if (it == writers_.end()) {
            return std::nullopt;
        }
        const auto name = names_.find(it->second.prefix);
        return RemoteWriter{name == names_.end() ? std::string() : name->second, it->second.strength, it->second.topic};
    }

private:
    struct Known {
        eprosima::fastrtps::rtps::GuidPrefix_t prefix;
        std::uint32_t strength;
        std::string topic;
    };
    DomainParticipantListener* user_;
    bool secure_;
    mutable std::mutex mutex_;
    std::map<eprosima::fastrtps::rtps::GuidPrefix_t, std::string> names_;
    std::map<eprosima::fastrtps::rtps::GuidPrefix_t, RemoteParticipant::Authentication> authentication_;
    std::map<EntityId, Known> writers_;
};

struct ParticipantCore::Impl {
    std::unique_ptr<Directory> directory;
    std::mutex mutex;
    Publisher* publisher = nullptr;
    Subscriber* subscriber = nullptr;
    std::map<std::string, Topic*, std::less<>> topics;

    Topic* topic_for(DomainParticipant* p, std::string_view name, TopicDataType* type) {
        TypeSupport support(type);  // owns `type` from here on
        // One participant registers a type name once, and every endpoint of that name then uses
        // that registration's (de)serializer: a decoded type and its serialized form
        // (serialized_type.hpp) in one participant would hand one's samples to the other's code.
        if (const auto existing = p->find_type(support.get_type_name());
            !existing.empty() && typeid(*existing.get()) != typeid(*type)) {
            throw DdsError("type " + support.get_type_name() +
                           " is registered in this participant in its other form (decoded or serialized): give the other a participant of its own");
        }
        if (auto it = topics.find(name); it != topics.end()) {
            if (it->second->get_type_name() != support.get_type_name()) {
                throw DdsError("topic '" + std::string(name) + "' is already used with type " +
                               it->second->get_type_name());
            }
            return it->second;
        }
        if (support.register_type(p) != ReturnCode_t::RETCODE_OK &&
            p->find_type(support.get_type_name()).empty()) {
            throw DdsError("cannot register type " + support.get_type_name());
        }
        Topic* topic = p->create_topic(std::string(name), support.get_type_name(), TOPIC_QOS_DEFAULT);
        if (topic == nullptr) {
            throw DdsError("cannot create topic '" + std::string(name) + "'");
        }
        topics.emplace(std::string(name), topic);
        return topic;
    }
};

ParticipantCore::ParticipantCore(DdsOptions opts, DomainParticipantListener* listener)
    : options(std::move(opts)), impl_(std::make_unique<Impl>()) {
    options.profiles_file =
        options.profiles_file.empty() ? default_profiles_file() : resolve_profiles_file(options.profiles_file);
    if (options.domain < 0 || options.domain > 232) {
        throw DdsError("domain id must be from 0 to 232, got " + std::to_string(options.domain));
    }
    if (options.vehicle.empty() || options.vehicle.find_first_of("*?[]/ ") != std::string::npos) {
        throw DdsError("vehicle name '" + options.vehicle + "' must be non-empty, without spaces, '/' or wildcards");
    }
    load_profiles(options.profiles_file);

    auto* factory = DomainParticipantFactory::get_instance();
    DomainParticipantQos pqos;
    factory->get_participant_qos_from_profile(kParticipantProfile, pqos);
    if (!options.shared_memory) {
        udp_only(pqos);
    }
    add_initial_peers(pqos, options.peers);
    set_own_addresses(pqos, options.addresses);
    if (options.rtps_guard) {
        guard_transports(pqos, !options.keys_dir.empty());
    }
    if (options.video_budget_bytes_per_s > 0) {
        // Ten slices a second: a frame waits at most 100 ms for its share, and the budget is
        // never spent in one burst that would fill the tether's queue ahead of commands.
        auto controller = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
        controller->name = kVideoFlowController;
        controller->max_bytes_per_period = static_cast<std::int32_t>(std::max<std::uint32_t>(options.video_budget_bytes_per_s / 10, 1));
        controller->period_ms = 100;
        pqos.flow_controllers().push_back(controller);
    }
    if (!options.keys_dir.empty()) {
        if (options.node.empty()) options.node = "topside";
        apply_security(pqos, options.keys_dir, options.node);
    }
    pqos.name(options.participant_name);
    impl_->directory = std::make_unique<Directory>(listener, !options.keys_dir.empty());
    participant = factory->create_participant(static_cast<DomainId_t>(options.domain), pqos, impl_->directory.get(),
                                              StatusMask::none());
    if (participant == nullptr) {
        throw DdsError("cannot create a DDS participant on domain " + std::to_string(options.domain) +
                       " with profile '" + kParticipantProfile + "' of " + options.profiles_file);
    }
    PublisherQos pub_qos = PUBLISHER_QOS_DEFAULT;
    pub_qos.partition().push_back(options.partition().c_str());
    impl_->publisher = participant->create_publisher(pub_qos);
    SubscriberQos sub_qos = SUBSCRIBER_QOS_DEFAULT;
    sub_qos.partition().push_back(options.partition().c_str());
    impl_->subscriber = participant->create_subscriber(sub_qos);
    if (impl_->publisher == nullptr || impl_->subscriber == nullptr) {
        throw DdsError("cannot create publisher/subscriber for partition " + options.partition());
    }
}

ParticipantCore::~ParticipantCore() {
    if (participant != nullptr) {
        participant->delete_contained_entities();
        DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
}

DataWriter* ParticipantCore::create_writer(std::string_view topic_name, TopicDataType* type, QosClass qos,
                                           const WriterOptions& options_) {
    std::lock_guard lock(impl_->mutex);
    Topic* topic = impl_->topic_for(participant, topic_name, type);
    const std::string profile = std::string(profile_stem(qos)) + "_writer";
    DataWriterQos wqos;
    if (impl_->publisher->get_datawriter_qos_from_profile(profile, wqos) != ReturnCode_t::RETCODE_OK) {
        throw DdsError("QoS profiles file '" + options.profiles_file + "' has no data_writer profile '" + profile + "'");
    }
    if (options_.ownership_strength) {
        wqos.ownership_strength().value = *options_.ownership_strength;
    }
    if (qos == QosClass::Video && options.video_budget_bytes_per_s > 0) {
        wqos.publish_mode().flow_controller_name = kVideoFlowController;
    }
    DataWriter* writer = impl_->publisher->create_datawriter(topic, wqos);
    if (writer == nullptr) {
        throw DdsError("cannot create writer on '" + std::string(topic_name) + "' with profile " + profile +
                       (options.keys_dir.empty() ? std::string()
                                                 : "; under DDS Security, node '" + options.node +
                                                       "' may not publish it (its permissions.p7s)"));
    }
    return writer;
}

DataReader* ParticipantCore::create_reader(std::string_view topic_name, TopicDataType* type, QosClass qos,
                                           DataReaderListener* listener) {
    std::lock_guard lock(impl_->mutex);
    Topic* topic = impl_->topic_for(participant, topic_name, type);
    const std::string profile = std::string(profile_stem(qos)) + "_reader";
    DataReaderQos rqos;
    if (impl_->subscriber->get_datareader_qos_from_profile(profile, rqos) != ReturnCode_t::RETCODE_OK) {
        throw DdsError("QoS profiles file '" + options.profiles_file + "' has no data_reader profile '" + profile + "'");
    }
    StatusMask mask = StatusMask::data_available() << StatusMask::liveliness_changed()
                      << StatusMask::requested_deadline_missed() << StatusMask::subscription_matched();
    DataReader* reader = impl_->subscriber->create_datareader(topic, rqos, listener, mask);
    if (reader == nullptr) {
        throw DdsError("cannot create reader on '" + std::string(topic_name) + "' with profile " + profile);
    }
    return reader;
}

void ParticipantCore::delete_writer(DataWriter* writer) {
    std::lock_guard lock(impl_->mutex);
    impl_->publisher->delete_datawriter(writer);
}

void ParticipantCore::delete_reader(DataReader* reader) {
    std::lock_guard lock(impl_->mutex);
    reader->set_listener(nullptr);
    impl_->subscriber->delete_datareader(reader);
}

void MatchSettling::heard_from(const EntityId& writer) {
    std::lock_guard lock(mutex_);
    announced_.try_emplace(writer, false);
}

void MatchSettling::matched(const EntityId& writer) {
    {
        std::lock_guard lock(mutex_);
        announced_[writer] = true;
    }
    changed_.notify_all();
}

void MatchSettling::unmatched(const EntityId& writer) {
    std::lock_guard lock(mutex_);
    announced_.erase(writer);
}

bool MatchSettling::wait_settled(Duration timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [this] {
        return std::all_of(announced_.begin(), announced_.end(), [](const auto& w) { return w.second; });
    });
}

bool wait_until(const std::function<bool()>& done, Duration timeout, const ShutdownSignal* shutdown) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!done()) {
        if (std::chrono::steady_clock::now() >= deadline || (shutdown != nullptr && shutdown->requested())) {
            return false;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
}

EntityId entity_id(const InstanceHandle_t& handle) {
    EntityId id;
    for (std::size_t i = 0; i < id.bytes.size(); ++i) {
        id.bytes[i] = handle.value[i];
    }
    return id;
}

std::int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
    return static_cast<std::int64_t>(t.seconds()) * 1000000000 + static_cast<std::int64_t>(t.nanosec());
}

std::chrono::steady_clock::duration deadline_of(DataReader* reader) {
    const auto& period = reader->get_qos().deadline().period;
    if (period == eprosima::fastrtps::c_TimeInfinite) {
        return std::chrono::steady_clock::duration::max();
    }
    // A little short of the period: a genuine miss comes after it, never before.
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::nanoseconds(period.to_ns())) * 9 / 10;
}

}  // namespace detail

Participant::Participant(DdsOptions options) : Participant(std::move(options), nullptr) {}

Participant::Participant(DdsOptions options, DomainParticipantListener* listener)
    : core_(std::make_shared<detail::ParticipantCore>(std::move(options), listener)) {}

Participant::~Participant() = default;

std::optional<RemoteWriter> detail::ParticipantCore::remote_writer(const EntityId& writer) const {
    return impl_->directory->writer(writer);
}

std::optional<RemoteWriter> Participant::remote_writer(const EntityId& writer) const { return core_->remote_writer(writer); }

std::vector<RemoteParticipant> detail::ParticipantCore::remote_participants(std::string_view name) const {
    return impl_->directory->participants(name);
}

std::vector<RemoteParticipant> Participant::remote_participants(std::string_view name) const {
    return core_->remote_participants(name);
}

const DdsOptions& Participant::options() const { return core_->options; }
DomainParticipant* Participant::raw() const { return core_->participant; }

}  // namespace tritonz
