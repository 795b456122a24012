#pragma once
// tritonz-recorder's node: every topic of the vehicle into dive files, the free-space floor kept,
// health saying what it records and why it stopped.

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "tritonz/common/heartbeat.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/recording/dive_directory.hpp"
#include "tritonz/recording/dive_recorder.hpp"
#include "tritonz/recording/topic_capture.hpp"
#include "tritonz/runtime/health.hpp"
#include "tritonz/runtime/participant.hpp"

namespace tritonz::recorder {

struct RecorderParams {
    std::uint64_t split_bytes = 256'000'000;
    std::uint64_t split_span_ns = 30ULL * 60 * 1'000'000'000;
};

class RecorderNode {
public:
    // `capture` makes the capture's own participant (see topic_capture.hpp).
    RecorderNode(Participant& participant, const DdsOptions& capture, recording::DiveDirectory directory, RecorderParams params);
    ~RecorderNode();
    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat);

private:
    void on_sample(const recording::ChannelInfo& channel, std::span<const std::uint8_t> cdr, std::uint64_t log_ns,
                   std::uint64_t publish_ns);
    void stop_recording_locked(const std::string& why);
    void report_locked();

    std::mutex mutex_;
    recording::DiveDirectory directory_;
    RecorderParams params_;
    std::unique_ptr<recording::DiveRecorder> recorder_;
    std::string stopped_because_;
    std::uint64_t dropped_ = 0;  // samples that arrived while not recording
    HealthReporter health_;
    std::unique_ptr<recording::TopicCapture> capture_;  // last: its callbacks use everything above
};

}  // namespace tritonz::recorder
