#include "tritonz/recording/topic_capture.hpp"

#include "tritonz/common/clock.hpp"

namespace tritonz::recording {

struct TopicCapture::Channel {
    ChannelInfo info;
    std::uint64_t count = 0;
    std::unique_ptr<AnySubscription> subscription;
};

TopicCapture::TopicCapture(const DdsOptions& options, const std::vector<const AnyTopic*>& topics, OnSample on_sample)
    : participant_(options), on_sample_(std::move(on_sample)) {
    for (const AnyTopic* t : topics) {
        auto ch = std::make_unique<Channel>();
        ch->info.topic = std::string(t->name());
        ch->info.type_name = t->type_name();
        ch->info.partition = participant_.options().partition();
        ch->info.qos_class = std::string(profile_stem(t->qos()));
        ch->info.carry_over = t->qos() == QosClass::State;
        channels_.push_back(std::move(ch));
    }
    // Readers only once every channel exists: a sample may arrive as the first reader matches.
    for (auto& ch : channels_) {
        Channel* c = ch.get();
        const AnyTopic* t = find_topic(c->info.topic);
        c->subscription = t->subscribe_serialized(participant_, [this, c](std::span<const std::uint8_t> cdr, const SampleMeta& meta) {
            // The arrival on this host's clock: the reception stamp Fast DDS took, else now.
            const auto log_time = static_cast<std::uint64_t>(meta.reception_stamp_ns > 0 ? meta.reception_stamp_ns : realtime_ns());
            const auto publish_time = static_cast<std::uint64_t>(std::max<std::int64_t>(meta.source_stamp_ns, 0));
            bool writer_known = false;
            {
                std::lock_guard lock(mutex_);
                writer_known = !c->info.writer.empty();
            }
            std::string writer;
            if (!writer_known) {  // outside mutex_: the directory has a lock of its own
                if (const auto w = participant_.remote_writer(meta.writer)) {
                    writer = w->participant;
                }
            }
            std::lock_guard lock(mutex_);
            if (c->info.writer.empty() && !writer.empty()) {
                c->info.writer = writer;
            }
            ++c->count;
            on_sample_(c->info, cdr, log_time, publish_time);
        });
    }
}

TopicCapture::~TopicCapture() { stop(); }

void TopicCapture::stop() {
    for (auto& ch : channels_) {
        ch->subscription.reset();
    }
}

std::vector<std::uint64_t> TopicCapture::counts() const {
    std::lock_guard lock(mutex_);
    std::vector<std::uint64_t> out;
    for (const auto& ch : channels_) {
        out.push_back(ch->count);
    }
    return out;
}

}  // namespace tritonz::recording
