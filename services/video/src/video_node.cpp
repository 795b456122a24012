#include "video_node.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>

namespace tritonz::video {

namespace {
constexpr std::size_t kMaxFrameBytes = 262144;  // the IDL's bound on VideoFrame.data
}

VideoNode::VideoNode(Participant& participant, FrameSource& source, const ObjectDetector& detector,
                     QualityAdapter& adapter, VideoNodeParams params, Clock& clock)
    : source_(source),
      detector_(detector),
      adapter_(adapter),
      params_(params),
      clock_(clock),
      budget_(params.budget_bytes_per_s),
      health_(participant, "video"),
      frame_writer_(participant.make_writer(topics::video_frame)),
      detections_writer_(participant.make_writer(topics::video_detections)),
      setting_writer_(participant.make_writer(topics::video_setting)) {
    setting_.backend(source.name().substr(0, source.name().find(' ')));
    setting_.levels(static_cast<std::uint8_t>(adapter.levels()));
    setting_.budget_bytes_per_s(params.budget_bytes_per_s);
    frame_msg_.encoding(msg::VIDEO_ENCODING_JPEG);
    detect_thread_ = std::thread([this] { detect_loop(); });
    health_.yield_to_older(participant, "two camera services would fight over one camera");
    feedback_reader_ = participant.make_reader(topics::video_feedback, [this](const msg::VideoFeedback& f) { on_feedback(f); });
}

VideoNode::~VideoNode() {
    feedback_reader_.reset();
    {
        std::lock_guard lock(detect_mutex_);
        detect_stop_ = true;
    }
    detect_cv_.notify_all();
    detect_thread_.join();
}

void VideoNode::on_feedback(const msg::VideoFeedback& f) {
    std::lock_guard lock(mutex_);
    ReceiverReport r{f.receiver().to_string(), f.received(), f.lost(), f.late()};
    if (adapter_.on_report(r, clock_.now())) {
        log_level_locked();
        publish_setting_locked();
    }
}

void VideoNode::log_level_locked() {
    const auto& l = adapter_.current();
    spdlog::info("video level {}/{}: {}x{} at {:.0f} fps, quality {} ({})", adapter_.level(), adapter_.levels() - 1,
                 l.width, l.height, l.fps, l.jpeg_quality, adapter_.reason());
}

void VideoNode::publish_setting_locked() {
    const auto& l = adapter_.current();
    setting_.width(static_cast<std::uint16_t>(l.width));
    setting_.height(static_cast<std::uint16_t>(l.height));
    setting_.fps(static_cast<float>(l.fps));
    setting_.jpeg_quality(static_cast<std::uint8_t>(l.jpeg_quality));
    setting_.level(static_cast<std::uint8_t>(adapter_.level()));
    setting_.reason(adapter_.reason().substr(0, 96));
    setting_writer_.publish(setting_);
}

void VideoNode::capture_one() {
    cv::Mat raw;
    std::string why;
    if (!source_.read(raw, why)) {
        spdlog::warn("camera {} lost: {}; retrying every {:.0f} s", source_.name(), why, to_seconds(params_.retry));
        health_.set(msg::HEALTH_DEGRADED, "camera lost: " + why);
        said_unavailable_ = true;
        return;
    }
    const std::uint64_t capture_ns = realtime_ns();
    VideoLevel level;
    {
        std::lock_guard lock(mutex_);
        level = adapter_.current();
    }
    if (raw.cols != level.width || raw.rows != level.height) {
        cv::resize(raw, raw, {level.width, level.height}, 0, 0, cv::INTER_AREA);
    }
    const TimePoint t0 = clock_.now();
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", raw, jpeg, {cv::IMWRITE_JPEG_QUALITY, level.jpeg_quality});
    const double encode_ms = to_seconds(clock_.now() - t0) * 1e3;
    if (jpeg.size() > kMaxFrameBytes) {
        if (oversized_++ % 100 == 0) {
            spdlog::warn("a {}x{} JPEG at quality {} is {} bytes, over the {} a frame may carry: not sent ({} so far)",
                         level.width, level.height, level.jpeg_quality, jpeg.size(), kMaxFrameBytes, oversized_);
        }
        return;
    }
    {
        std::lock_guard lock(mutex_);
        if (!budget_.admit(jpeg.size(), clock_.now())) {
            ++held_back_;  // not sent: a frame the flow controller could not finish would be lost anyway
            return;
        }
        ++admitted_;
    }
    frame_msg_.hdr().seq(++seq_);
    frame_msg_.hdr().stamp_ns(realtime_ns());
    frame_msg_.capture_stamp_ns(capture_ns);
    frame_msg_.width(static_cast<std::uint16_t>(raw.cols));
    frame_msg_.height(static_cast<std::uint16_t>(raw.rows));
    frame_msg_.data(std::move(jpeg));
    frame_writer_.publish(frame_msg_);
    {
        std::lock_guard lock(mutex_);
        encode_ms_.push_back(encode_ms);
        bytes_this_second_ += frame_msg_.data().size();
    }
    {
        std::lock_guard lock(detect_mutex_);
        detect_frame_ = raw;
        detect_seq_ = seq_;
    }
    detect_cv_.notify_one();
}

void VideoNode::detect_loop() {
    const Duration period = from_seconds(1.0 / detector_.config().rate_hz);
    TimePoint next = clock_.now();
    msg::Detections out;
    std::uint32_t done_seq = 0;
    for (;;) {
        cv::Mat frame;
        std::uint32_t seq = 0;
        {
            std::unique_lock lock(detect_mutex_);
            detect_cv_.wait(lock, [&] { return detect_stop_ || detect_seq_ != done_seq; });
            if (detect_stop_) {
                return;
            }
            frame = detect_frame_;
            seq = detect_seq_;
        }
        done_seq = seq;
        const auto found = detector_.detect(frame);
        out.hdr().seq(out.hdr().seq() + 1);
        out.hdr().stamp_ns(realtime_ns());
        out.frame_seq(seq);
        out.objects().clear();
        for (const auto& f : found) {
            msg::Detection d;
            d.label(f.label);
            d.confidence(f.confidence);
            d.x(f.x);
            d.y(f.y);
            d.width(f.width);
            d.height(f.height);
            out.objects().push_back(d);
        }
        detections_writer_.publish(out);
        next += period;
        const TimePoint now = clock_.now();
        if (next < now) {
            next = now;
        }
        clock_.sleep_until(next);  // at most rate_hz frames a second are looked at
    }
}

void VideoNode::run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) {
    TimePoint next_retry{0};
    TimePoint next_second = clock_.now() + std::chrono::seconds(1);
    TimePoint next_frame = clock_.now();
    {
        std::lock_guard lock(mutex_);
        publish_setting_locked();
    }
    while (!shutdown.requested()) {
        heartbeat.beat();
        if (health_.yield_reason()) {
            break;
        }
        const TimePoint now = clock_.now();
        if (!source_.is_open()) {
            if (now >= next_retry) {
                next_retry = now + params_.retry;
                if (const auto why = source_.open()) {
                    if (!said_unavailable_) {
                        spdlog::warn("camera {} unavailable: {}; retrying every {:.0f} s", source_.name(), *why,
                                     to_seconds(params_.retry));
                        health_.set(msg::HEALTH_DEGRADED, "camera unavailable: " + *why);
                        said_unavailable_ = true;
                    }
                } else {
                    spdlog::info("camera {} {}", source_.name(), said_unavailable_ ? "back" : "open");
                    said_unavailable_ = false;
                }
            }
            if (!source_.is_open()) {
                shutdown.wait_for(std::chrono::milliseconds(100));
                continue;
            }
        }
        capture_one();
        if (now >= next_second) {
            next_second += std::chrono::seconds(1);
            std::lock_guard lock(mutex_);
            // Frames held back for the budget count like frames a receiver lost.
            const bool stepped = held_back_ > 0 ? adapter_.on_report({"the byte budget", admitted_, held_back_, 0}, now)
                                                : adapter_.tick(now);
            if (stepped) {
                log_level_locked();
            }
            admitted_ = 0;
            held_back_ = 0;
            if (!encode_ms_.empty()) {
                auto mid = encode_ms_.begin() + static_cast<std::ptrdiff_t>(encode_ms_.size() / 2);
                std::nth_element(encode_ms_.begin(), mid, encode_ms_.end());
                setting_.encode_ms(static_cast<float>(*mid));
            }
            setting_.sent_bytes_per_s(static_cast<float>(bytes_this_second_));
            encode_ms_.clear();
            bytes_this_second_ = 0;
            publish_setting_locked();
            if (!said_unavailable_) {
                const auto& l = adapter_.current();
                health_.set(msg::HEALTH_OK, fmt::format("{} {}x{} at {:.0f} fps, quality {}, level {}/{}, {:.0f} kB/s",
                                                        source_.name(), l.width, l.height, l.fps, l.jpeg_quality,
                                                        adapter_.level(), adapter_.levels() - 1,
                                                        setting_.sent_bytes_per_s() / 1e3));
            }
        }
        double fps;
        {
            std::lock_guard lock(mutex_);
            fps = adapter_.current().fps;
        }
        next_frame += from_seconds(1.0 / fps);
        if (next_frame < clock_.now()) {
            next_frame = clock_.now();  // a slow camera or encoder: no burst to catch up
        }
        clock_.sleep_until(next_frame);
    }
    spdlog::info("stopping after {} frames", seq_);
    if (const auto reason = health_.yield_reason()) {
        throw std::runtime_error(*reason);
    }
}

}  // namespace tritonz::video
