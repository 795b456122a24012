#pragma once
// The `sim` camera: an underwater scene drawn with OpenCV (blue-green water, noise, drifting
// particles, two ArUco markers and two coloured buoys, the frame number and capture time burned
// in) that pans with the vehicle's heading. Deterministic for a seed, so a test knows what a
// frame holds and where.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace tritonz::video {

// One object as the last render drew it, in pixels; off-screen objects are not listed.
struct DrawnObject {
    std::string label;  // "aruco:7", or the buoy's colour label, e.g. "orange"
    cv::Rect box;
};

class SyntheticScene {
public:
    static constexpr double kFieldOfViewRad = 1.05;  // 60 degrees across, like the Pi camera v2

    SyntheticScene(int width, int height, std::uint64_t seed);
    // `heading_rad` is the vehicle's (0 north, + clockwise): objects sit at fixed bearings.
    cv::Mat render(std::uint64_t frame_no, std::uint64_t capture_ns, double heading_rad);
    const std::vector<DrawnObject>& drawn() const { return drawn_; }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    struct Object {
        std::string label;
        int marker_id;       // -1: a buoy
        cv::Scalar bgr;      // buoys
        double bearing_rad;  // world bearing from the vehicle
        double row;          // centre, as a share of the height
        double size;         // as a share of the height
    };
    int width_;
    int height_;
    std::uint64_t seed_;
    cv::Mat water_;                 // the gradient, made once
    std::vector<cv::Mat> noise_;    // a few fixed noise fields, one added per frame
    std::vector<cv::Point2d> particles_;  // start positions and drift, from the seed
    std::vector<cv::Point2d> drift_;
    std::vector<Object> objects_;
    std::vector<cv::Mat> markers_;  // per object with a marker id: its image with a quiet zone
    std::vector<DrawnObject> drawn_;
};

}  // namespace tritonz::video
