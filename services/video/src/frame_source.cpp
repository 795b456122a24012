#include "tritonz/video/frame_source.hpp"

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

#include <filesystem>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/video/synthetic_scene.hpp"

namespace tritonz::video {

SourceConfig load_source_config(const ConfigSection& config) {
    SourceConfig c;
    c.backend = config.choice("backend", "sim", {"sim", "v4l2", "gstreamer", "file"});
    c.device = config.text("device", c.device);
    c.pipeline = config.text("pipeline", "");
    c.file = config.file_path("file", "", ConfigSection::Missing::Allowed);
    c.width = static_cast<int>(config.integer("width", 640, 64, 1920));
    c.height = static_cast<int>(config.integer("height", 480, 48, 1080));
    c.fps = config.number("fps", 30.0, 1.0, 60.0);
    c.seed = static_cast<std::uint64_t>(config.integer("sim_seed", 1, 0, 1L << 40));
    if (c.backend == "gstreamer" && c.pipeline.empty()) {
        config.fail("pipeline", "the gstreamer backend needs a pipeline ending in appsink");
    }
    if (c.backend == "file" && c.file.empty()) {
        config.fail("file", "the file backend needs a video file");
    }
    return c;
}

namespace {

class SimSource : public FrameSource {
public:
    SimSource(const SourceConfig& c, HeadingSource heading)
        : scene_(c.width, c.height, c.seed), heading_(std::move(heading)) {}
    std::string name() const override { return "sim"; }
    std::optional<std::string> open() override { return std::nullopt; }
    bool is_open() const override { return true; }
    bool read(cv::Mat& frame, std::string&) override {
        const double heading = heading_ ? heading_().value_or(0.0) : 0.0;
        frame = scene_.render(frame_no_++, realtime_ns(), heading);
        return true;
    }

private:
    SyntheticScene scene_;
    HeadingSource heading_;
    std::uint64_t frame_no_ = 0;
};

// V4L2, GStreamer and files: all through cv::VideoCapture, which says little when it fails,
// so the cases a pilot meets (no such device, not a camera, unplugged) are told apart here.
class CaptureSource : public FrameSource {
public:
    explicit CaptureSource(SourceConfig c) : c_(std::move(c)) {
        // OpenCV's own warnings would repeat on every retry; ours say it once.
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
    }
    std::string name() const override {
        if (c_.backend == "v4l2") {
            return "v4l2 " + c_.device;
        }
        return c_.backend == "file" ? "file " + c_.file : "gstreamer";
    }
    bool is_open() const override { return cap_.isOpened(); }
    std::optional<std::string> open() override {
        if (cap_.isOpened()) {
            return std::nullopt;
        }
        bool ok = false;
        if (c_.backend == "v4l2") {
            if (!std::filesystem::exists(c_.device)) {
                return c_.device + " does not exist (camera not plugged in?)";
            }
            ok = cap_.open(c_.device, cv::CAP_V4L2);
            if (ok) {
                cap_.set(cv::CAP_PROP_FRAME_WIDTH, c_.width);
                cap_.set(cv::CAP_PROP_FRAME_HEIGHT, c_.height);
                cap_.set(cv::CAP_PROP_FPS, c_.fps);
            } else {
                return c_.device + " exists but is not a V4L2 capture device OpenCV can open";
            }
        } else if (c_.backend == "gstreamer") {
            ok = cap_.open(c_.pipeline, cv::CAP_GSTREAMER);
            if (!ok) {
                return "the GStreamer pipeline did not start (is the camera there, does it end in appsink?)";
            }
        } else {
            if (!std::filesystem::exists(c_.file)) {
                return c_.file + " does not exist";
            }
            ok = cap_.open(c_.file, cv::CAP_ANY);
            if (!ok) {
                return c_.file + " is not a video file OpenCV can read";
            }
        }
        return std::nullopt;
    }
    bool read(cv::Mat& frame, std::string& why) override {
        if (cap_.read(frame) && !frame.empty()) {
            return true;
        }
        if (c_.backend == "file" && cap_.set(cv::CAP_PROP_POS_FRAMES, 0) && cap_.read(frame) && !frame.empty()) {
            return true;  // played in a loop
        }
        cap_.release();
        why = c_.backend == "file" ? "no frame could be read from " + c_.file : "no frame: device unplugged or stopped";
        return false;
    }

private:
    SourceConfig c_;
    cv::VideoCapture cap_;
};

}  // namespace

std::unique_ptr<FrameSource> make_frame_source(const SourceConfig& config, HeadingSource heading) {
    if (config.backend == "sim") {
        return std::make_unique<SimSource>(config, std::move(heading));
    }
    return std::make_unique<CaptureSource>(config);
}

}  // namespace tritonz::video
