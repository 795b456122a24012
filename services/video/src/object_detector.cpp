#include "tritonz/video/object_detector.hpp"

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>

#include "tritonz/common/config.hpp"

namespace tritonz::video {

DetectorConfig load_detector_config(const ConfigSection& section) {
    DetectorConfig c;
    c.aruco = section.boolean("aruco", true);
    c.rate_hz = section.number("rate_hz", 10.0, 0.5, 60.0);
    for (const auto& b : section.list("blobs")) {
        BlobSpec s;
        s.label = b.text("label", "");
        if (s.label.empty() || s.label.size() > 31) {
            b.fail("label", "a blob needs a label of 1 to 31 characters");
        }
        const auto lo = b.numbers("hsv_low", 3, 0, 255);
        const auto hi = b.numbers("hsv_high", 3, 0, 255);
        if (lo[0] > 179 || hi[0] > 179) {
            b.fail("hsv_low", "hue is 0-179 in OpenCV's HSV");
        }
        s.hsv_low = cv::Scalar(lo[0], lo[1], lo[2]);
        s.hsv_high = cv::Scalar(hi[0], hi[1], hi[2]);
        s.min_area_px = b.number("min_area_px", 60.0, 1.0, 1e7);
        c.blobs.push_back(s);
    }
    return c;
}

ObjectDetector::ObjectDetector(DetectorConfig config) : config_(std::move(config)) {}

std::vector<Found> ObjectDetector::detect(const cv::Mat& bgr) const {
    std::vector<Found> out;
    if (bgr.empty()) {
        return out;
    }
    const float w = static_cast<float>(bgr.cols);
    const float h = static_cast<float>(bgr.rows);
    auto add = [&](std::string label, float confidence, const cv::Rect& r) {
        out.push_back({std::move(label), confidence, static_cast<float>(r.x) / w, static_cast<float>(r.y) / h,
                       static_cast<float>(r.width) / w, static_cast<float>(r.height) / h});
    };
    if (config_.aruco) {
        static const auto dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
        static const auto params = cv::aruco::DetectorParameters::create();
        cv::Mat gray;
        cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
        std::vector<std::vector<cv::Point2f>> corners;
        std::vector<int> ids;
        cv::aruco::detectMarkers(gray, dict, corners, ids, params);
        for (std::size_t i = 0; i < ids.size(); ++i) {
            add("aruco:" + std::to_string(ids[i]), 1.0f, cv::boundingRect(corners[i]));
        }
    }
    if (!config_.blobs.empty()) {
        cv::Mat hsv;
        cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
        const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
        for (const auto& spec : config_.blobs) {
            cv::Mat mask;
            cv::inRange(hsv, spec.hsv_low, spec.hsv_high, mask);
            cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
            std::vector<std::vector<cv::Point>> contours;
            cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
            for (const auto& c : contours) {
                const double area = cv::contourArea(c);
                if (area < spec.min_area_px) {
                    continue;
                }
                const cv::Rect r = cv::boundingRect(c);
                // A filled disc covers pi/4 of its box: how round and solid the blob is.
                const float fill = static_cast<float>(area / std::max(1, r.area()) / 0.785);
                add(spec.label, std::clamp(fill, 0.0f, 1.0f), r);
            }
        }
    }
    if (out.size() > 32) {  // video/detections holds 32: the largest first
        std::sort(out.begin(), out.end(), [](const Found& a, const Found& b) { return a.width * a.height > b.width * b.height; });
        out.resize(32);
    }
    return out;
}

}  // namespace tritonz::video
