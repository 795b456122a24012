#pragma once
// ArUco markers (OpenCV's aruco, dictionary 4X4_50) and colour blobs (an HSV range each, from
// config). Runs beside capture on the latest frame, never in its path.

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace tritonz {
class ConfigSection;
}

namespace tritonz::video {

struct BlobSpec {
    std::string label;   // "orange"
    cv::Scalar hsv_low;  // OpenCV HSV: H 0-179, S and V 0-255
    cv::Scalar hsv_high;
    double min_area_px = 60;  // at the frame's own size; particles and noise stay below it
};

struct DetectorConfig {
    bool aruco = true;
    std::vector<BlobSpec> blobs;
    double rate_hz = 10;  // at most this many frames a second are looked at
};
DetectorConfig load_detector_config(const ConfigSection& section);

// A box normalised to the frame, as video/detections carries it.
struct Found {
    std::string label;
    float confidence = 0;
    float x = 0, y = 0, width = 0, height = 0;
};

class ObjectDetector {
public:
    explicit ObjectDetector(DetectorConfig config);
    std::vector<Found> detect(const cv::Mat& bgr) const;
    const DetectorConfig& config() const { return config_; }

private:
    DetectorConfig config_;
};

}  // namespace tritonz::video
