#include "recorder_node.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

namespace tritonz::recorder {

RecorderNode::RecorderNode(Participant& participant, const DdsOptions& capture, recording::DiveDirectory directory,
                           RecorderParams params)
    : directory_(std::move(directory)), params_(params), health_(participant, "recorder") {
    std::error_code ec;
    std::filesystem::create_directories(directory_.dir(), ec);
    if (ec) {
        throw std::runtime_error("cannot create the dive directory " + directory_.dir() + ": " + ec.message());
    }
    // What a recorder killed while writing held for its summary.
    for (const auto& e : std::filesystem::directory_iterator(directory_.dir(), ec)) {
        if (e.path().extension() == ".reserve") {
            std::filesystem::remove(e.path(), ec);
        }
    }
    {
        std::lock_guard lock(mutex_);
        const auto floor = directory_.keep_floor("");
        for (const auto& f : floor.deleted) {
            spdlog::warn("free space below the floor: removed the oldest dive {}", f);
        }
        if (floor.may_record) {
            recording::DiveOptions o;
            o.file_name = [this](int) { return directory_.next_file(realtime_ns()); };
            o.split_bytes = params_.split_bytes;
            o.split_span_ns = params_.split_span_ns;
            recorder_ = std::make_unique<recording::DiveRecorder>(std::move(o));
            spdlog::info("recording every topic to {}", recorder_->files().back().path);
        } else {
            stop_recording_locked(floor.reason);
        }
        report_locked();
    }
    health_.yield_to_older(participant, "two recorders writing the same dives");
    std::vector<const AnyTopic*> topics;
    for (const auto& t : all_topics()) {
        topics.push_back(t.get());
    }
    capture_ = std::make_unique<recording::TopicCapture>(
        capture, topics, [this](const recording::ChannelInfo& c, std::span<const std::uint8_t> cdr, std::uint64_t log_ns,
                                    std::uint64_t publish_ns) { on_sample(c, cdr, log_ns, publish_ns); });
}

RecorderNode::~RecorderNode() {
    capture_.reset();  // no sample after this
    std::lock_guard lock(mutex_);
    if (recorder_) {
        try {
            recorder_->close();
            spdlog::info("closed {} ({} messages)", recorder_->files().back().path, recorder_->messages());
        } catch (const recording::McapError& e) {
            spdlog::error("closing the dive file: {}", e.what());
        }
    }
}

void RecorderNode::on_sample(const recording::ChannelInfo& channel, std::span<const std::uint8_t> cdr, std::uint64_t log_ns,
                             std::uint64_t publish_ns) {
    std::lock_guard lock(mutex_);
    if (!recorder_) {
        ++dropped_;
        return;
    }
    try {
        const auto files = recorder_->files().size();
        recorder_->record(channel, cdr, log_ns, publish_ns);
        if (recorder_->files().size() != files) {
            spdlog::info("next dive file {}", recorder_->files().back().path);
        }
    } catch (const recording::McapError& e) {
        stop_recording_locked(e.what());
    }
}

void RecorderNode::stop_recording_locked(const std::string& why) {
    if (recorder_) {
        try {
            recorder_->close();
        } catch (const recording::McapError& e) {
            spdlog::error("closing {} after the error: {} (it reads back up to its last complete chunk)",
                          recorder_->files().back().path, e.what());
        }
        recorder_.reset();
    }
    stopped_because_ = why;
    spdlog::error("recording stopped: {}", why);
    health_.set(msg::HEALTH_DEGRADED, "not recording: " + why);
}

void RecorderNode::report_locked() {
    if (!recorder_) {
        return;
    }
    const auto& f = recorder_->files().back();
    health_.set(msg::HEALTH_OK, fmt::format("recording {} ({} messages, {:.1f} MB)", std::filesystem::path(f.path).filename().string(),
                                            recorder_->messages(), static_cast<double>(recorder_->current_file_bytes()) / 1e6));
}

void RecorderNode::run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) {
    while (!shutdown.wait_for(std::chrono::seconds(1))) {
        heartbeat.beat();
        if (const auto why = health_.yield_reason()) {
            spdlog::error("{}", *why);
            return;
        }
        std::lock_guard lock(mutex_);
        if (recorder_) {
            const auto floor = directory_.keep_floor(recorder_->files().back().path);
            for (const auto& f : floor.deleted) {
                spdlog::warn("free space below the floor: removed the oldest dive {}", f);
            }
            if (!floor.may_record) {
                stop_recording_locked(floor.reason);
                continue;
            }
            try {
                recorder_->flush();  // a quiet vehicle's samples reach the card within a second too
            } catch (const recording::McapError& e) {
                stop_recording_locked(e.what());
                continue;
            }
            report_locked();
        }
    }
}

}  // namespace tritonz::recorder
