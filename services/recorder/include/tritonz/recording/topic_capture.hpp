#pragma once
// The data space's samples as they arrive, serialized, for a DiveRecorder: one reader per topic
// on the vehicle, with each topic's own QoS (state topics' current values come with the match, as
// to any late joiner). In a participant of its own: a participant that also reads or writes the
// decoded types (health, say) cannot hold their serialized form.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "tritonz/recording/dive_recorder.hpp"
#include "tritonz/runtime/participant.hpp"
#include "tritonz/runtime/topic_registry.hpp"

namespace tritonz::recording {

class TopicCapture {
public:
    // Called on Fast DDS threads, one call at a time (the capture serialises them).
    using OnSample = std::function<void(const ChannelInfo& channel, std::span<const std::uint8_t> cdr,
                                        std::uint64_t log_time_ns, std::uint64_t publish_time_ns)>;
    TopicCapture(const DdsOptions& options, const std::vector<const AnyTopic*>& topics, OnSample on_sample);
    ~TopicCapture();
    TopicCapture(const TopicCapture&) = delete;
    TopicCapture& operator=(const TopicCapture&) = delete;

    // Samples per topic so far, in the order of the topics given.
    std::vector<std::uint64_t> counts() const;
    // Stops the callbacks (readers deleted) before the recorder is closed.
    void stop();

private:
    struct Channel;
    Participant participant_;
    OnSample on_sample_;
    mutable std::mutex mutex_;
    std::vector<std::unique_ptr<Channel>> channels_;
};

}  // namespace tritonz::recording
