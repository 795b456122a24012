#pragma once
// What every topside receiver of video/frame needs (the web page's server, video save and view,
// the benchmark): the newest frame to wait on, the newest detections, and a video/feedback
// report once a second so the video service can step its quality down or up.

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tritonz/runtime/latest.hpp"
#include "tritonz/runtime/participant.hpp"
#include "tritonz/video/receiver_stats.hpp"

namespace tritonz::cli {

struct ReceivedFrame {
    std::uint32_t seq = 0;
    std::uint64_t capture_ns = 0;
    std::uint64_t receipt_ns = 0;
    std::uint16_t width = 0;
    std::uint16_t height = 0;
    std::vector<std::uint8_t> jpeg;
};

// Writes the frame's JPEG as received (no re-encoding) to `path`.
void save_jpeg(const ReceivedFrame& frame, const std::string& path);

class VideoReceiver {
public:
    VideoReceiver(Participant& p, std::string name);
    ~VideoReceiver();
    // The first frame newer than `after_receipt_ns` (0: any), or nullptr after `timeout`.
    std::shared_ptr<const ReceivedFrame> wait_newer(std::uint64_t after_receipt_ns, Duration timeout) const;
    std::shared_ptr<const ReceivedFrame> latest() const;
    std::optional<msg::Detections> detections() const { return detections_.value(); }
    std::uint64_t frames() const;

private:
    void report_loop();

    mutable std::mutex mutex_;
    mutable std::condition_variable cv_;
    std::shared_ptr<const ReceivedFrame> latest_;
    std::uint64_t frames_ = 0;
    video::ReceiverStats stats_;
    SteadyClock steady_clock_;
    std::string name_;
    bool stop_ = false;
    Writer<msg::VideoFeedback> feedback_writer_;
    std::thread reporter_;
    Reader<msg::VideoFrame> frame_reader_;
    Latest<msg::Detections> detections_;
};

}  // namespace tritonz::cli
