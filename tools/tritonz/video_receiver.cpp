#include "video_receiver.hpp"

#include <fstream>

#include "tritonz/common/clock.hpp"

namespace tritonz::cli {

VideoReceiver::VideoReceiver(Participant& p, std::string name)
    : name_(std::move(name)),
      feedback_writer_(p.make_writer(topics::video_feedback)),
      detections_(p, topics::video_detections) {
    reporter_ = std::thread([this] { report_loop(); });
    frame_reader_ = p.make_reader(topics::video_frame, [this](const msg::VideoFrame& f) {
        auto frame = std::make_shared<ReceivedFrame>();
        frame->seq = f.hdr().seq();
        frame->capture_ns = f.capture_stamp_ns();
        frame->receipt_ns = realtime_ns();
        frame->width = f.width();
        frame->height = f.height();
        frame->jpeg = f.data();
        {
            std::lock_guard lock(mutex_);
            stats_.on_frame(frame->seq, frame->capture_ns, frame->receipt_ns, steady_clock_.now());
            latest_ = std::move(frame);
            ++frames_;
        }
        cv_.notify_all();
    });
}

VideoReceiver::~VideoReceiver() {
    frame_reader_.reset();
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    cv_.notify_all();
    reporter_.join();
}

void VideoReceiver::report_loop() {
    msg::VideoFeedback report;
    report.receiver(name_.substr(0, 32));
    report.window_ms(1000);
    std::unique_lock lock(mutex_);
    while (!cv_.wait_for(lock, std::chrono::seconds(1), [this] { return stop_; })) {
        const auto w = stats_.take();
        if (w.received + w.lost == 0) {
            continue;  // no video: nothing to say about it
        }
        report.hdr().seq(report.hdr().seq() + 1);
        report.hdr().stamp_ns(realtime_ns());
        report.received(w.received);
        report.lost(w.lost);
        report.late(w.late);
        report.latency_p50_ms(static_cast<float>(w.latency_p50_ms.value_or(0.0)));
        lock.unlock();
        feedback_writer_.publish(report);
        lock.lock();
    }
}

std::shared_ptr<const ReceivedFrame> VideoReceiver::wait_newer(std::uint64_t after_receipt_ns, Duration timeout) const {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return stop_ || (latest_ && latest_->receipt_ns > after_receipt_ns); });
    return latest_ && latest_->receipt_ns > after_receipt_ns ? latest_ : nullptr;
}

std::shared_ptr<const ReceivedFrame> VideoReceiver::latest() const {
    std::lock_guard lock(mutex_);
    return latest_;
}

void save_jpeg(const ReceivedFrame& frame, const std::string& path) {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(frame.jpeg.data()), static_cast<std::streamsize>(frame.jpeg.size()));
}

std::uint64_t VideoReceiver::frames() const {
    std::lock_guard lock(mutex_);
    return frames_;
}

}  // namespace tritonz::cli
