#pragma once
// Where frames come from, chosen in config: a V4L2 device through OpenCV, a GStreamer pipeline
// (the Pi camera through libcamerasrc), a video file played in a loop, or the synthetic scene.
// A source that cannot open or stops giving frames says why; the node retries, never exits.

#include <opencv2/core.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace tritonz {
class ConfigSection;
}

namespace tritonz::video {

struct SourceConfig {
    std::string backend = "sim";  // sim | v4l2 | gstreamer | file
    std::string device = "/dev/video0";
    std::string pipeline;
    std::string file;
    int width = 640;
    int height = 480;
    double fps = 30;
    std::uint64_t seed = 1;  // sim
};
SourceConfig load_source_config(const ConfigSection& config);

class FrameSource {
public:
    virtual ~FrameSource() = default;
    virtual std::string name() const = 0;  // "v4l2 /dev/video0"
    // Opens when closed; nullopt when open, else why it could not.
    virtual std::optional<std::string> open() = 0;
    virtual bool is_open() const = 0;
    // The next frame (BGR), or false with the source closed and `why` set: unplugged, ended.
    virtual bool read(cv::Mat& frame, std::string& why) = 0;
};

// The heading the sim source pans with; nullopt where no ground truth is heard.
using HeadingSource = std::function<std::optional<double>()>;

std::unique_ptr<FrameSource> make_frame_source(const SourceConfig& config, HeadingSource heading = {});

}  // namespace tritonz::video
