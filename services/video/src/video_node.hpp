#pragma once
// Wires capture, JPEG and detection to the data space: video/frame (video class, through the
// participant's flow controller), video/detections from a thread of its own on the latest
// frame, video/setting and health once a second and on every change, video/feedback in.

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "tritonz/common/heartbeat.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/runtime/health.hpp"
#include "tritonz/runtime/participant.hpp"
#include "tritonz/video/byte_budget.hpp"
#include "tritonz/video/frame_source.hpp"
#include "tritonz/video/object_detector.hpp"
#include "tritonz/video/quality_adapter.hpp"

namespace tritonz::video {

struct VideoNodeParams {
    std::uint32_t budget_bytes_per_s = 0;
    Duration retry = std::chrono::seconds(1);
};

class VideoNode {
public:
    VideoNode(Participant& participant, FrameSource& source, const ObjectDetector& detector, QualityAdapter& adapter,
              VideoNodeParams params, Clock& clock);
    ~VideoNode();
    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat);

private:
    void capture_one();
    void publish_setting_locked();
    void log_level_locked();
    void detect_loop();
    void on_feedback(const msg::VideoFeedback& f);

    // State first.
    FrameSource& source_;
    const ObjectDetector& detector_;
    QualityAdapter& adapter_;
    VideoNodeParams params_;
    Clock& clock_;
    std::mutex mutex_;  // adapter_, setting_, the second's figures
    msg::VideoSetting setting_;
    std::vector<double> encode_ms_;
    std::uint64_t bytes_this_second_ = 0;
    std::uint32_t seq_ = 0;
    msg::VideoFrame frame_msg_;
    ByteBudget budget_;
    std::uint32_t admitted_ = 0;   // this second's frames the budget let through ...
    std::uint32_t held_back_ = 0;  // ... and held back
    bool said_unavailable_ = false;
    std::uint32_t oversized_ = 0;

    // The detector's mailbox: the newest frame only.
    std::mutex detect_mutex_;
    std::condition_variable detect_cv_;
    cv::Mat detect_frame_;
    std::uint32_t detect_seq_ = 0;
    bool detect_stop_ = false;

    // Writers next.
    HealthReporter health_;
    Writer<msg::VideoFrame> frame_writer_;
    Writer<msg::Detections> detections_writer_;
    Writer<msg::VideoSetting> setting_writer_;
    std::thread detect_thread_;
    // Readers last.
    Reader<msg::VideoFeedback> feedback_reader_;
};

}  // namespace tritonz::video
