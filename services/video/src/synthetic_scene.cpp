#include "tritonz/video/synthetic_scene.hpp"

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>

namespace tritonz::video {

namespace {
double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }
}  // namespace

SyntheticScene::SyntheticScene(int width, int height, std::uint64_t seed) : width_(width), height_(height), seed_(seed) {
    // Light from above: bright teal at the top, dark blue-green below.
    water_.create(height, width, CV_8UC3);
    for (int r = 0; r < height; ++r) {
        const double t = static_cast<double>(r) / std::max(1, height - 1);
        water_.row(r).setTo(cv::Scalar(150 - 70 * t, 120 - 60 * t, 40 - 25 * t));
    }
    cv::RNG rng(seed);
    for (int i = 0; i < 4; ++i) {
        cv::Mat n(height, width, CV_8UC3);
        rng.fill(n, cv::RNG::UNIFORM, 0, 12);
        noise_.push_back(n);
    }
    for (int i = 0; i < 60; ++i) {
        particles_.emplace_back(rng.uniform(0.0, 1.0), rng.uniform(0.0, 1.0));
        drift_.emplace_back(rng.uniform(-0.002, 0.002), rng.uniform(-0.004, -0.001));  // sinking slowly
    }
    // Two markers and two buoys spread over the first 110 degrees of bearing, so several are in
    // view at heading 0.
    objects_ = {
        {"aruco:3", 3, {}, -0.30, 0.45, 0.22},
        {"aruco:7", 7, {}, 0.28, 0.60, 0.18},
        {"orange", -1, cv::Scalar(0, 110, 255), 0.05, 0.30, 0.12},
        {"yellow", -1, cv::Scalar(0, 230, 240), 1.6, 0.55, 0.14},
    };
    const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
    for (const auto& o : objects_) {
        cv::Mat m;
        if (o.marker_id >= 0) {
            const int side = std::max(24, static_cast<int>(o.size * height));
            cv::Mat inner;
            cv::aruco::drawMarker(dict, o.marker_id, side, inner, 1);
            cv::copyMakeBorder(inner, m, side / 6, side / 6, side / 6, side / 6, cv::BORDER_CONSTANT, cv::Scalar(255));
            cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
        }
        markers_.push_back(m);
    }
}

cv::Mat SyntheticScene::render(std::uint64_t frame_no, std::uint64_t capture_ns, double heading_rad) {
    cv::Mat img;
    cv::add(water_, noise_[frame_no % noise_.size()], img);
    drawn_.clear();
    for (std::size_t i = 0; i < objects_.size(); ++i) {
        const auto& o = objects_[i];
        const double off = wrap(o.bearing_rad - heading_rad);
        const int cx = static_cast<int>(std::lround(width_ / 2.0 + off / kFieldOfViewRad * width_));
        const int cy = static_cast<int>(std::lround(o.row * height_));
        if (o.marker_id >= 0) {
            const cv::Mat& m = markers_[i];
            cv::Rect box(cx - m.cols / 2, cy - m.rows / 2, m.cols, m.rows);
            if ((box & cv::Rect(0, 0, width_, height_)) != box) {
                continue;  // only whole markers: a cut one is not a fair test of the detector
            }
            m.copyTo(img(box));
            drawn_.push_back({o.label, cv::Rect(box.x + m.cols / 8, box.y + m.rows / 8, m.cols * 6 / 8, m.rows * 6 / 8)});
        } else {
            const int radius = static_cast<int>(o.size * height_ / 2);
            cv::Rect box(cx - radius, cy - radius, 2 * radius + 1, 2 * radius + 1);
            if ((box & cv::Rect(0, 0, width_, height_)).area() == 0) {
                continue;
            }
            cv::circle(img, {cx, cy}, radius, o.bgr, cv::FILLED, cv::LINE_AA);
            drawn_.push_back({o.label, box & cv::Rect(0, 0, width_, height_)});
        }
    }
    // Particles are small and grey: the blob detector must not take them for buoys.
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        const double f = static_cast<double>(frame_no);
        double x = particles_[i].x + drift_[i].x * f - wrap(heading_rad) / kFieldOfViewRad;
        double y = particles_[i].y + drift_[i].y * f;
        x -= std::floor(x);
        y -= std::floor(y);
        cv::circle(img, {static_cast<int>(x * width_), static_cast<int>(y * height_)}, 1 + static_cast<int>(i % 2),
                   cv::Scalar(170, 180, 175), cv::FILLED);
    }
    const double scale = height_ / 480.0;
    const std::string stamp = "frame " + std::to_string(frame_no) + "  t " + std::to_string(capture_ns / 1000000) + " ms";
    cv::putText(img, stamp, {static_cast<int>(8 * scale), height_ - static_cast<int>(10 * scale)}, cv::FONT_HERSHEY_SIMPLEX,
                0.5 * scale, cv::Scalar(230, 230, 230), 1, cv::LINE_AA);
    return img;
}

}  // namespace tritonz::video
