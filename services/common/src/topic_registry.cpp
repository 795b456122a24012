#include "tritonz/runtime/topic_registry.hpp"

#include "tritonz/runtime/message_codec.hpp"
#include "tritonz/runtime/serialized_type.hpp"

namespace tritonz {

namespace {

template <class Spec>
class TypedTopic final : public AnyTopic {
    using T = typename Spec::Type;

public:
    explicit TypedTopic(const Spec& spec) : spec_(spec), type_name_(typename Spec::Support().getName()) {}

    std::string_view name() const override { return spec_.name; }
    std::string type_name() const override { return type_name_; }
    QosClass qos() const override { return spec_.qos; }
    Writers writers() const override { return spec_.writers; }

    std::unique_ptr<AnySubscription> subscribe(Participant& p, SampleFormat format, OnSample cb) const override {
        struct Sub final : AnySubscription {
            Reader<T> reader;
            int matched_writers() const override { return reader.matched_writers(); }
        };
        auto sub = std::make_unique<Sub>();
        sub->reader = p.make_reader(spec_, [format, cb = std::move(cb)](const T& sample, const SampleMeta& info) {
            switch (format) {
                case SampleFormat::None: cb(std::string(), info); break;
                case SampleFormat::Text: cb(to_text(sample), info); break;
                case SampleFormat::Json: cb(to_json(sample), info); break;
            }
        });
        return sub;
    }

    std::unique_ptr<AnyPublication> publication(Participant& p, const std::string& values, bool check_ranges,
                                                const WriterOptions& options) const override {
        struct Pub final : AnyPublication {
            Writer<T> writer;
            T sample;
            bool publish() override { return writer.publish(sample); }
            int matched_readers() const override { return writer.matched_readers(); }
            bool wait_matched(Duration timeout, const ShutdownSignal* shutdown) const override {
                return writer.wait_matched(timeout, shutdown);
            }
            std::string text() const override { return to_text(sample); }
            bool wait_acknowledged(Duration timeout) override { return writer.wait_acknowledged(timeout); }
        };
        auto pub = std::make_unique<Pub>();
        apply_yaml(values, pub->sample, type_name_, check_ranges);
        pub->writer = p.make_writer(spec_, options);
        return pub;
    }

    std::string render_values(const std::string& values, bool check_ranges) const override {
        T sample;
        apply_yaml(values, sample, type_name_, check_ranges);
        return to_text(sample);
    }

    std::unique_ptr<AnySubscription> subscribe_serialized(Participant& p, OnSerialized cb) const override {
        struct Sub final : AnySubscription {
            Reader<SerializedSample> reader;
            int matched_writers() const override { return reader.matched_writers(); }
        };
        auto sub = std::make_unique<Sub>();
        sub->reader = p.make_reader(serialized_spec(), [cb = std::move(cb)](const SerializedSample& s, const SampleMeta& info) {
            cb(s.bytes, info);
        });
        return sub;
    }

    std::unique_ptr<SerializedPublication> serialized_publication(Participant& p, const WriterOptions& options) const override {
        struct Pub final : SerializedPublication {
            Writer<SerializedSample> writer;
            SerializedSample sample;
            bool write(std::span<const std::uint8_t> cdr) override {
                sample.bytes.assign(cdr.begin(), cdr.end());
                return writer.publish(sample);
            }
            int matched_readers() const override { return writer.matched_readers(); }
            bool wait_acknowledged(Duration timeout) override { return writer.wait_acknowledged(timeout); }
        };
        auto pub = std::make_unique<Pub>();
        pub->writer = p.make_writer(serialized_spec(), options);
        return pub;
    }

    std::string decode_json(std::span<const std::uint8_t> cdr) const override {
        T sample;
        if (!decode(cdr, sample)) {
            throw ValueError("a " + std::to_string(cdr.size()) + "-byte sample that does not decode as " + type_name_);
        }
        return to_json(sample);
    }

    std::vector<std::pair<std::string, std::string>> decode_fields(std::span<const std::uint8_t> cdr) const override {
        T sample;
        if (!decode(cdr, sample)) {
            throw ValueError("a " + std::to_string(cdr.size()) + "-byte sample that does not decode as " + type_name_);
        }
        return to_fields(sample);
    }

    bool restamp(std::vector<std::uint8_t>& cdr, std::uint64_t stamp_ns) const override {
        T sample;
        if (!decode(cdr, sample)) {
            return false;
        }
        sample.hdr().stamp_ns(stamp_ns);
        typename Spec::Support support;
        eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&sample)());
        if (!support.serialize(&sample, &payload)) {
            return false;
        }
        cdr.assign(payload.data, payload.data + payload.length);
        return true;
    }

private:
    static bool decode(std::span<const std::uint8_t> cdr, T& sample) {
        if (cdr.size() < 4) {
            return false;
        }
        eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
        std::copy(cdr.begin(), cdr.end(), payload.data);
        payload.length = static_cast<std::uint32_t>(cdr.size());
        typename Spec::Support support;
        return support.deserialize(&payload, &sample);
    }

    struct SerializedSpec {
        using Type = SerializedSample;
        using Support = SerializedPubSubType<typename Spec::Support>;
        std::string_view name;
        QosClass qos;
        Writers writers;
    };
    SerializedSpec serialized_spec() const { return {spec_.name, spec_.qos, spec_.writers}; }

    Spec spec_;
    std::string type_name_;
};

std::vector<std::unique_ptr<AnyTopic>> make_all() {
    std::vector<std::unique_ptr<AnyTopic>> out;
#define TRITONZ_ADD_TOPIC(id, ...) \
    out.push_back(std::make_unique<TypedTopic<std::remove_cvref_t<decltype(topics::id)>>>(topics::id));
    TRITONZ_TOPIC_LIST(TRITONZ_ADD_TOPIC)
#undef TRITONZ_ADD_TOPIC
    return out;
}

}  // namespace

const std::vector<std::unique_ptr<AnyTopic>>& all_topics() {
    static const auto topics = make_all();
    return topics;
}

const AnyTopic* find_topic(std::string_view name) {
    for (const auto& t : all_topics()) {
        if (t->name() == name) {
            return t.get();
        }
    }
    return nullptr;
}

}  // namespace tritonz
