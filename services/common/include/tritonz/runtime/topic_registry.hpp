#pragma once
// Every topic of the contract behind one type-erased interface, so tools can echo, count and
// publish any of them by name without a switch over types.

#include <functional>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {

enum class SampleFormat { None, Text, Json };

class AnySubscription {
public:
    virtual ~AnySubscription() = default;
    virtual int matched_writers() const = 0;
};

class AnyPublication {
public:
    virtual ~AnyPublication() = default;
    virtual bool publish() = 0;  // stamps a fresh header each time
    virtual int matched_readers() const = 0;
    virtual bool wait_matched(Duration timeout, const ShutdownSignal* shutdown) const = 0;
    virtual std::string text() const = 0;
    // Reliable writers: true once every matched reader acknowledged what was written.
    virtual bool wait_acknowledged(Duration timeout) = 0;
};

// Writes serialized samples as they are (SerializedSample): what `tritonz play` sends.
class SerializedPublication {
public:
    virtual ~SerializedPublication() = default;
    virtual bool write(std::span<const std::uint8_t> cdr) = 0;
    virtual int matched_readers() const = 0;
    virtual bool wait_acknowledged(Duration timeout) = 0;
};

class AnyTopic {
public:
    using OnSample = std::function<void(const std::string& rendered, const SampleMeta& meta)>;
    using OnSerialized = std::function<void(std::span<const std::uint8_t> cdr, const SampleMeta& meta)>;
    virtual ~AnyTopic() = default;
    virtual std::string_view name() const = 0;
    virtual std::string type_name() const = 0;
    virtual QosClass qos() const = 0;
    virtual Writers writers() const = 0;
    virtual std::unique_ptr<AnySubscription> subscribe(Participant& p, SampleFormat format, OnSample cb) const = 0;
    // `values` is YAML applied over a default sample; throws ValueError naming the bad field.
    virtual std::unique_ptr<AnyPublication> publication(Participant& p, const std::string& values, bool check_ranges,
                                                        const WriterOptions& options) const = 0;
    // Checks values without touching DDS.
    virtual std::string render_values(const std::string& values, bool check_ranges) const = 0;
    // Samples as the CDR bytes that arrived (encapsulation header first), for the recorder.
    virtual std::unique_ptr<AnySubscription> subscribe_serialized(Participant& p, OnSerialized cb) const = 0;
    virtual std::unique_ptr<SerializedPublication> serialized_publication(Participant& p, const WriterOptions& options) const = 0;
    // A serialized sample of this type as a JSON line; throws ValueError when it does not decode.
    virtual std::string decode_json(std::span<const std::uint8_t> cdr) const = 0;
    // Each scalar field as (path, text), "thrusters[0].effort"; throws ValueError as decode_json.
    virtual std::vector<std::pair<std::string, std::string>> decode_fields(std::span<const std::uint8_t> cdr) const = 0;
    // Sets the sample's hdr.stamp_ns (a played sample stamped as made now); false when the bytes
    // do not decode.
    virtual bool restamp(std::vector<std::uint8_t>& cdr, std::uint64_t stamp_ns) const = 0;
};

const std::vector<std::unique_ptr<AnyTopic>>& all_topics();
const AnyTopic* find_topic(std::string_view name);  // nullptr when not in the contract


}  // namespace tritonz
