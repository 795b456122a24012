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

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "tritonz/common/clock.hpp"
#include "tritonz/runtime/topics.hpp"

namespace tritonz {

class DdsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct DdsOptions {
    int domain = 0;
    std::string vehicle = "tritonz";
    std::string profiles_file;  // empty: FASTDDS_DEFAULT_PROFILES_FILE, then the shipped LAN profile
    std::string participant_name = "tritonz";

    // Defaults overridden by TRITONZ_DOMAIN, TRITONZ_VEHICLE and FASTDDS_DEFAULT_PROFILES_FILE.
    static DdsOptions from_environment();
    std::string partition() const { return "tritonz/" + vehicle; }
};

// Path of the profile file shipped in deploy/profiles, used when nothing else is given.
std::string default_profiles_file();

// Loads a profiles file once per process. Throws DdsError with Fast DDS's own reason on failure.
void load_profiles(const std::string& path);

struct WriterOptions {
    std::optional<std::uint32_t> ownership_strength;
};

struct ReaderEvents {
    // alive / not-alive writer counts after the change, and the writer that changed.
    std::function<void(int alive, int not_alive, const eprosima::fastdds::dds::InstanceHandle_t& writer)>
        on_liveliness_changed;
    // The instance (for keyed topics, one per key) that missed its deadline.
    std::function<void(const eprosima::fastdds::dds::InstanceHandle_t& instance)> on_deadline_missed;
};

namespace detail {
class ParticipantCore;
}

template <class T>
class Writer {
public:
    Writer() = default;
    Writer(std::shared_ptr<detail::ParticipantCore> core, eprosima::fastdds::dds::DataWriter* writer);
    Writer(Writer&&) noexcept = default;
    Writer& operator=(Writer&&) noexcept = default;
    ~Writer();

    // Stamps hdr (source time, next sequence number) and writes. False when DDS refused it.
    bool publish(T& sample);
    int matched_readers() const;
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
    using Callback = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;

    Reader() = default;
    Reader(Reader&&) noexcept = default;
    Reader& operator=(Reader&&) noexcept = default;
    ~Reader();

    int matched_writers() const;
    std::uint64_t samples_received() const { return listener_ ? listener_->count.load() : 0; }
    eprosima::fastdds::dds::DataReader* raw() const { return reader_; }

private:
    friend class Participant;
    struct Listener : eprosima::fastdds::dds::DataReaderListener {
        Callback callback;
        ReaderEvents events;
        std::atomic<std::uint64_t> count{0};
        void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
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
    explicit Participant(DdsOptions options,
                         eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
    ~Participant();
    Participant(const Participant&) = delete;
    Participant& operator=(const Participant&) = delete;

    template <class Spec>
    Writer<typename Spec::Type> make_writer(const Spec& spec, const WriterOptions& options = {});

    template <class Spec>
    Reader<typename Spec::Type> make_reader(const Spec& spec, typename Reader<typename Spec::Type>::Callback cb,
                                            ReaderEvents events = {});

    const DdsOptions& options() const;
    eprosima::fastdds::dds::DomainParticipant* raw() const;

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
Writer<T>::~Writer() {
    if (core_ && writer_ != nullptr) {
        core_->delete_writer(writer_);
    }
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

template <class T>
bool Writer<T>::wait_acknowledged(Duration timeout) const {
    const auto ns = timeout.count();
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000))) ==
           ReturnCode_t::RETCODE_OK;
}

template <class T>
Reader<T>::~Reader() {
    if (core_ && reader_ != nullptr) {
        core_->delete_reader(reader_);
    }
}

template <class T>
int Reader<T>::matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
}

template <class T>
void Reader<T>::Listener::on_data_available(eprosima::fastdds::dds::DataReader* reader) {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) {
            count.fetch_add(1);
            if (callback) {
                callback(sample, info);
            }
        }
    }
}

template <class T>
void Reader<T>::Listener::on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                                                const eprosima::fastdds::dds::LivelinessChangedStatus& status) {
    if (events.on_liveliness_changed) {
        events.on_liveliness_changed(status.alive_count, status.not_alive_count, status.last_publication_handle);
    }
}

template <class T>
void Reader<T>::Listener::on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                                       const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) {
    if (events.on_deadline_missed) {
        events.on_deadline_missed(status.last_instance_handle);
    }
}

template <class Spec>
Writer<typename Spec::Type> Participant::make_writer(const Spec& spec, const WriterOptions& options) {
    auto* writer = core_->create_writer(spec.name, new typename Spec::Support(), spec.qos, options);
    return Writer<typename Spec::Type>(core_, writer);
}

template <class Spec>
Reader<typename Spec::Type> Participant::make_reader(const Spec& spec,
                                                     typename Reader<typename Spec::Type>::Callback cb,
                                                     ReaderEvents events) {
    Reader<typename Spec::Type> reader;
    reader.core_ = core_;
    reader.listener_ = std::make_unique<typename Reader<typename Spec::Type>::Listener>();
    reader.listener_->callback = std::move(cb);
    reader.listener_->events = std::move(events);
    reader.reader_ = core_->create_reader(spec.name, new typename Spec::Support(), spec.qos, reader.listener_.get());
    return reader;
}

}  // namespace tritonz
