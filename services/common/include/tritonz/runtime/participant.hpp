#pragma once
// One DDS participant per process, with the vehicle's partition and the QoS profiles of
// deploy/profiles, and typed writers/readers that hide Fast DDS boilerplate.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <compare>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/runtime/topics.hpp"

namespace tritonz {

class DdsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct DdsOptions {
    int domain = 0;
    std::string vehicle = "tritonz";
    // A shipped profile by name ("lan", "tether") or a file path; empty: the LAN profile.
    std::string profiles_file;
    // IPv4 addresses of hosts that discovery announcements also go to by unicast, for
    // links that lose or block multicast: the vehicle lists the topside and the topside the vehicle.
    std::vector<std::string> peers;
    // This host's own IPv4 addresses on the link, announced as where discovery reaches it. Two
    // addresses on one tether interface: Fast DDS sends each discovery datagram to both, so it is
    // lost only when both copies are (docs/tether.md, "Two addresses per side"). Empty: every interface's.
    std::vector<std::string> addresses;
    std::string participant_name = "tritonz";
    // The RTPS guard (rtps_guard_transport.hpp) in front of the network transports, and shared
    // memory where a profile of one's own has it (neither shipped profile does). Only the command
    // benchmark turns these off, to measure the guard on the UDP path.
    bool rtps_guard = true;
    bool shared_memory = true;
    // Bytes per second that all of this participant's video-class writers may send together,
    // through one Fast DDS flow controller (2.9 cannot declare one in XML). 0: no cap.
    std::uint32_t video_budget_bytes_per_s = 0;
    // DDS Security (security.hpp): a keys directory made by `tritonz keys`, and this process's
    // node in it. Empty keys_dir: no security. The node defaults by role: services "vehicle",
    // the gateway "gateway", `tritonz web` "web", other CLI verbs "topside".
    std::string keys_dir;
    std::string node;

    // `base` (the defaults, or what `tritonz` read from its topside.yaml) overridden by
    // TRITONZ_DOMAIN, TRITONZ_VEHICLE, TRITONZ_PEERS and TRITONZ_ADDRESSES (comma-separated),
    // TRITONZ_PROFILE, else FASTDDS_DEFAULT_PROFILES_FILE, TRITONZ_KEYS and TRITONZ_NODE.
    // `set_by`, if given, receives each setting the environment gave and its variable
    // ("vehicle" -> "TRITONZ_VEHICLE"; the settings: domain vehicle profile keys node peers addresses).
    static DdsOptions from_environment(DdsOptions base, std::map<std::string, std::string>* set_by = nullptr);
    static DdsOptions from_environment();
    std::string partition() const { return "tritonz/" + vehicle; }
};

// Path of the profile file shipped in deploy/profiles, used when nothing else is given.
std::string default_profiles_file();
// "lan" or "tether": that shipped file; anything else is taken as a path. Throws DdsError for
// a bare name that is not shipped.
std::string resolve_profiles_file(const std::string& name_or_path);

// Loads a profiles file once per process. Throws DdsError with Fast DDS's own reason on failure.
void load_profiles(const std::string& path);

struct WriterOptions {
    std::optional<std::uint32_t> ownership_strength;
};

// Which remote writer, or which instance of a keyed topic, a sample or event is about. Opaque:
// compare and order them, nothing more, so node code never holds Fast DDS handles.
struct EntityId {
    std::array<std::uint8_t, 16> bytes{};
    auto operator<=>(const EntityId&) const = default;
};

// Two entities of one participant: their GUIDs share the 12-byte prefix.
inline bool same_participant(const EntityId& a, const EntityId& b) {
    return std::equal(a.bytes.begin(), a.bytes.begin() + 12, b.bytes.begin());
}

// What the few readers that need more than the sample get with it.
struct SampleMeta {
    EntityId writer;
    EntityId instance;
    std::int64_t source_stamp_ns = 0;     // the writer's clock when it wrote
    std::int64_t reception_stamp_ns = 0;  // this host's clock when it arrived
};

// A remote writer as discovery announced it: what ownership picked it for, and whose it is.
struct RemoteWriter {
    std::string participant;  // its participant's name ("tritonz-teleop"); "" before that was announced
    std::uint32_t strength = 0;
    std::string topic;
    bool operator==(const RemoteWriter&) const = default;
};

// A remote participant whose announcement discovery heard (plaintext even with DDS Security on),
// and how far this participant's authentication with it has gone.
struct RemoteParticipant {
    enum class Authentication { NotNeeded, Running, Done, Failed };
    std::string name;  // "tritonz-propulsion"
    Authentication authentication = Authentication::NotNeeded;
};

struct ReaderEvents {
    // alive / not-alive writer counts after the change, and the writer that changed.
    std::function<void(int alive, int not_alive, const EntityId& writer)> on_liveliness_changed;
    // The instance (for keyed topics, one per key) that missed its deadline.
    std::function<void(const EntityId& instance)> on_deadline_missed;
};

namespace detail {
class ParticipantCore;

// Fast DDS 2.9 tells a reader's listener of a new match in two calls, fetching the listener
// afresh for each, and deleting the reader sets it to null; the writer's first sample can arrive
// on another thread between the two. A reader deleted on its first sample (status --once, every
// wait-for-one-sample verb) then crashed the process in
// EDP::pairing_remote_writer_with_local_reader_after_security. A reader waits, before it is
// deleted, until every writer it heard from has been announced as matched: the second call is
// what announces it, so after that Fast DDS no longer reads the listener for that match.
class MatchSettling {
public:
    void heard_from(const EntityId& writer);
    void matched(const EntityId& writer);
    void unmatched(const EntityId& writer);
    // False if a writer heard from was still unannounced after `timeout`.
    bool wait_settled(Duration timeout);

private:
    std::mutex mutex_;
    std::condition_variable changed_;
    std::map<EntityId, bool> announced_;  // writers matched or heard from, and whether announced
};
}  // namespace detail

template <class T>
class Writer {
public:
    Writer() = default;
    Writer(std::shared_ptr<detail::ParticipantCore> core, eprosima::fastdds::dds::DataWriter* writer);
    Writer(Writer&& other) noexcept { *this = std::move(other); }
    // Deletes the writer held before taking `other`'s (a defaulted move would leak it).
    Writer& operator=(Writer&& other) noexcept;
    ~Writer() { reset(); }
    void reset();

    // Stamps hdr (source time, next sequence number) and writes. False when DDS refused it.
    bool publish(T& sample);
    int matched_readers() const;
    // True once at least `count` readers matched; false after `timeout` or on shutdown.
    bool wait_matched(Duration timeout, const ShutdownSignal* shutdown = nullptr, int count = 1) const;
    // Reliable writers: true once every matched reader acknowledged all that was written.
    bool wait_acknowledged(Duration timeout) const;
    std::uint32_t last_seq() const { return seq_; }
    eprosima::fastdds::dds::DataWriter* raw() const { return writer_; }

private:
    std::shared_ptr<detail::ParticipantCore> core_;
    eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
    std::uint32_t seq_ = 0;
};

template <class T>
class Reader {
public:
    using Callback = std::function<void(const T&, const SampleMeta&)>;

    Reader() = default;
    Reader(Reader&& other) noexcept { *this = std::move(other); }
    // Deletes the reader held before taking `other`'s: a defaulted move would free the listener
    // while Fast DDS still calls it.
    Reader& operator=(Reader&& other) noexcept;
    ~Reader() { reset(); }
    void reset();

    int matched_writers() const;
    bool wait_matched(Duration timeout, const ShutdownSignal* shutdown = nullptr, int count = 1) const;
    std::uint64_t samples_received() const { return listener_ ? listener_->count.load() : 0; }
    eprosima::fastdds::dds::DataReader* raw() const { return reader_; }

private:
    friend class Participant;
    struct Listener : eprosima::fastdds::dds::DataReaderListener {
        Callback callback;
        ReaderEvents events;
        std::atomic<std::uint64_t> count{0};
        // Fast DDS 2.9 can report a deadline missed for an instance as its first sample arrives
        // (seen 0.07-0.22 s after a second writer started, before the sample was taken). A miss
        // is passed on only for an instance that delivered and then stayed silent for the
        // requested deadline.
        std::chrono::steady_clock::duration deadline{std::chrono::steady_clock::duration::max()};
        std::mutex arrivals_mutex;
        std::map<EntityId, std::chrono::steady_clock::time_point> last_arrival;
        detail::MatchSettling matches;
        void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
        void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                     const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override;
        void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                                   const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
        void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                          const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&) override;
    };
    std::shared_ptr<detail::ParticipantCore> core_;
    std::unique_ptr<Listener> listener_;
    eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

class Participant {
public:
    explicit Participant(DdsOptions options);
    // For DiscoveryMonitor, the one user of participant-level discovery callbacks.
    Participant(DdsOptions options, eprosima::fastdds::dds::DomainParticipantListener* listener);
    ~Participant();
    Participant(const Participant&) = delete;
    Participant& operator=(const Participant&) = delete;

    template <class Spec>
    Writer<typename Spec::Type> make_writer(const Spec& spec, const WriterOptions& options = {});

    // `on_sample` is void(const T&), or void(const T&, const SampleMeta&) where the writer,
    // instance or stamps matter. Called on a Fast DDS thread: lock what it touches.
    template <class Spec, class F>
    Reader<typename Spec::Type> make_reader(const Spec& spec, F on_sample, ReaderEvents events = {});
    // A reader that only matches (e.g. to be seen by a writer); samples are dropped.
    template <class Spec>
    Reader<typename Spec::Type> make_reader(const Spec& spec) {
        return make_reader(spec, [](const typename Spec::Type&) {});
    }

    const DdsOptions& options() const;
    eprosima::fastdds::dds::DomainParticipant* raw() const;
    // The writer a sample came from (SampleMeta::writer), once discovery announced it.
    std::optional<RemoteWriter> remote_writer(const EntityId& writer) const;
    // Every remote participant heard and not yet gone; with a name, only those of that name.
    std::vector<RemoteParticipant> remote_participants(std::string_view name = {}) const;

private:
    std::shared_ptr<detail::ParticipantCore> core_;
};

namespace detail {

class ParticipantCore {
public:
    ParticipantCore(DdsOptions options, eprosima::fastdds::dds::DomainParticipantListener* listener);
    ~ParticipantCore();

    eprosima::fastdds::dds::DataWriter* create_writer(std::string_view topic,
                                                      eprosima::fastdds::dds::TopicDataType* type,
                                                      QosClass qos, const WriterOptions& options);
    eprosima::fastdds::dds::DataReader* create_reader(std::string_view topic,
                                                      eprosima::fastdds::dds::TopicDataType* type,
                                                      QosClass qos,
                                                      eprosima::fastdds::dds::DataReaderListener* listener);
    void delete_writer(eprosima::fastdds::dds::DataWriter* writer);
    void delete_reader(eprosima::fastdds::dds::DataReader* reader);
    std::optional<RemoteWriter> remote_writer(const EntityId& writer) const;
    std::vector<RemoteParticipant> remote_participants(std::string_view name) const;

    DdsOptions options;
    eprosima::fastdds::dds::DomainParticipant* participant = nullptr;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

template <class T>
concept HasHeader = requires(T t) { t.hdr().seq(); };

}  // namespace detail

// ---- templates ----

template <class T>
Writer<T>::Writer(std::shared_ptr<detail::ParticipantCore> core, eprosima::fastdds::dds::DataWriter* writer)
    : core_(std::move(core)), writer_(writer) {}

template <class T>
void Writer<T>::reset() {
    if (core_ && writer_ != nullptr) {
        core_->delete_writer(writer_);
    }
    writer_ = nullptr;
    core_.reset();
}

template <class T>
Writer<T>& Writer<T>::operator=(Writer&& other) noexcept {
    if (this != &other) {
        reset();
        core_ = std::move(other.core_);
        writer_ = std::exchange(other.writer_, nullptr);
        seq_ = other.seq_;
    }
    return *this;
}

template <class T>
bool Writer<T>::publish(T& sample) {
    if constexpr (detail::HasHeader<T>) {
        sample.hdr().seq(++seq_);
        sample.hdr().stamp_ns(realtime_ns());
    }
    return writer_->write(&sample);
}

template <class T>
int Writer<T>::matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
}

namespace detail {
// Polls `done` every few milliseconds until it holds, `timeout` passes or shutdown is asked.
bool wait_until(const std::function<bool()>& done, Duration timeout, const ShutdownSignal* shutdown);
EntityId entity_id(const eprosima::fastdds::dds::InstanceHandle_t& handle);
std::int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t);
std::chrono::steady_clock::duration deadline_of(eprosima::fastdds::dds::DataReader* reader);
}  // namespace detail

template <class T>
bool Writer<T>::wait_matched(Duration timeout, const ShutdownSignal* shutdown, int count) const {
    return detail::wait_until([&] { return matched_readers() >= count; }, timeout, shutdown);
}

template <class T>
bool Writer<T>::wait_acknowledged(Duration timeout) const {
    const auto ns = timeout.count();
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000))) ==
           ReturnCode_t::RETCODE_OK;
}

template <class T>
void Reader<T>::reset() {
    if (core_ && reader_ != nullptr) {
        listener_->matches.wait_settled(std::chrono::milliseconds(200));  // the race lasts microseconds
        core_->delete_reader(reader_);  // first: no callback after this
    }
    reader_ = nullptr;
    listener_.reset();
    core_.reset();
}

template <class T>
Reader<T>& Reader<T>::operator=(Reader&& other) noexcept {
    if (this != &other) {
        reset();
        core_ = std::move(other.core_);
        listener_ = std::move(other.listener_);
        reader_ = std::exchange(other.reader_, nullptr);
    }
    return *this;
}

template <class T>
int Reader<T>::matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
}

template <class T>
bool Reader<T>::wait_matched(Duration timeout, const ShutdownSignal* shutdown, int count) const {
    return detail::wait_until([&] { return matched_writers() >= count; }, timeout, shutdown);
}

template <class T>
void Reader<T>::Listener::on_data_available(eprosima::fastdds::dds::DataReader* reader) {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
            count.fetch_add(1);
            matches.heard_from(detail::entity_id(info.publication_handle));
            if (events.on_deadline_missed) {
                std::lock_guard lock(arrivals_mutex);
                last_arrival[detail::entity_id(info.instance_handle)] = std::chrono::steady_clock::now();
            }
            if (callback) {
                callback(sample, SampleMeta{detail::entity_id(info.publication_handle),
                                            detail::entity_id(info.instance_handle),
                                            detail::to_ns(info.source_timestamp),
                                            detail::to_ns(info.reception_timestamp)});
            }
        }
    }
}

template <class T>
void Reader<T>::Listener::on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                                  const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) {
    const EntityId writer = detail::entity_id(status.last_publication_handle);
    if (status.current_count_change > 0) {
        matches.matched(writer);
    } else if (status.current_count_change < 0) {
        matches.unmatched(writer);
    }
}

template <class T>
void Reader<T>::Listener::on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                                                const eprosima::fastdds::dds::LivelinessChangedStatus& status) {
    if (events.on_liveliness_changed) {
        events.on_liveliness_changed(status.alive_count, status.not_alive_count,
                                     detail::entity_id(status.last_publication_handle));
    }
}

template <class T>
void Reader<T>::Listener::on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                                       const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) {
    if (!events.on_deadline_missed) {
        return;
    }
    const EntityId instance = detail::entity_id(status.last_instance_handle);
    {
        std::lock_guard lock(arrivals_mutex);
        const auto it = last_arrival.find(instance);
        if (it == last_arrival.end() || std::chrono::steady_clock::now() - it->second < deadline) {
            return;  // spurious: nothing delivered yet, or delivered within the deadline
        }
    }
    events.on_deadline_missed(instance);
}

template <class Spec>
Writer<typename Spec::Type> Participant::make_writer(const Spec& spec, const WriterOptions& options) {
    auto* writer = core_->create_writer(spec.name, new typename Spec::Support(), spec.qos, options);
    return Writer<typename Spec::Type>(core_, writer);
}

template <class Spec, class F>
Reader<typename Spec::Type> Participant::make_reader(const Spec& spec, F on_sample, ReaderEvents events) {
    using T = typename Spec::Type;
    Reader<T> reader;
    reader.core_ = core_;
    reader.listener_ = std::make_unique<typename Reader<T>::Listener>();
    if constexpr (std::is_invocable_v<F&, const T&, const SampleMeta&>) {
        reader.listener_->callback = std::move(on_sample);
    } else {
        static_assert(std::is_invocable_v<F&, const T&>, "a reader callback is void(const T&) or void(const T&, const SampleMeta&)");
        reader.listener_->callback = [f = std::move(on_sample)](const T& sample, const SampleMeta&) mutable { f(sample); };
    }
    reader.listener_->events = std::move(events);
    reader.reader_ = core_->create_reader(spec.name, new typename Spec::Support(), spec.qos, reader.listener_.get());
    reader.listener_->deadline = detail::deadline_of(reader.reader_);
    return reader;
}

}  // namespace tritonz
