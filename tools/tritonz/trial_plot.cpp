#include "trial_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tritonz::cli {

namespace {

const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);

double nice_step(double range) {
    const double raw = range / 6.0;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0}) {
        if (raw <= m * mag) {
            return m * mag;
        }
    }
    return 10 * mag;
}

struct Series {
    const std::vector<cv::Point2d>& points;
    cv::Scalar colour;
    int thickness = 2;
};

void panel(cv::Mat& img, cv::Rect area, const std::vector<Series>& series, const std::string& ylabel, double tmax,
           double ymin, double ymax, double marker_t) {
    const auto font = cv::FONT_HERSHEY_SIMPLEX;
    const int left = area.x + 70;
    const int right = area.x + area.width - 20;
    const int top = area.y + 20;
    const int bottom = area.y + area.height - 45;
    auto map = [&](double t, double y) {
        return cv::Point(static_cast<int>(left + (right - left) * t / tmax),
                         static_cast<int>(bottom - (bottom - top) * (y - ymin) / (ymax - ymin)));
    };
    const double tstep = nice_step(tmax);
    for (double t = 0; t <= tmax + 1e-9; t += tstep) {
        cv::line(img, map(t, ymin), map(t, ymax), kGrid, 1);
        cv::putText(img, fmt::format("{:g}", t), map(t, ymin) + cv::Point(-8, 20), font, 0.45, kInk, 1, cv::LINE_AA);
    }
    const double ystep = nice_step(ymax - ymin);
    ymin = std::floor(ymin / ystep) * ystep;
    for (double y = ymin; y <= ymax + 1e-9; y += ystep) {
        if (std::abs(y) < ystep * 1e-6) {
            y = 0;  // not -5.55e-17 from the sum of steps
        }
        cv::line(img, map(0, y), map(tmax, y), std::abs(y) < 1e-9 ? cv::Scalar(170, 170, 170) : kGrid, 1);
        cv::putText(img, fmt::format("{:g}", y), map(0, y) + cv::Point(-45, 5), font, 0.45, kInk, 1, cv::LINE_AA);
    }
    cv::rectangle(img, cv::Point(left, top), cv::Point(right, bottom), kInk, 1);
    if (marker_t > 0) {
        cv::line(img, map(marker_t, ymin), map(marker_t, ymax), cv::Scalar(160, 160, 160), 1, cv::LINE_AA);
    }
    for (const auto& line : series) {
        std::vector<cv::Point> poly;
        for (const auto& p : line.points) {
            poly.push_back(map(p.x, std::clamp(p.y, ymin, ymax)));
        }
        if (poly.size() > 1) {
            cv::polylines(img, poly, false, line.colour, line.thickness, cv::LINE_AA);
        }
    }
    cv::putText(img, ylabel, cv::Point(area.x + 8, top - 5), font, 0.5, kInk, 1, cv::LINE_AA);
    cv::putText(img, "time (s)", cv::Point((left + right) / 2 - 30, bottom + 38), font, 0.5, kInk, 1, cv::LINE_AA);
}

}  // namespace

void write_trial_png(const std::string& path, const std::vector<TrialSample>& samples, const std::string& title,
                     const TrialResult& result) {
    cv::Mat img(760, 900, CV_8UC3, cv::Scalar(255, 255, 255));
    std::vector<cv::Point2d> distance;
    std::vector<cv::Point2d> speed;
    const double t0 = samples.empty() ? 0.0 : samples.front().time_s;
    double dmax = 1;
    double vmax = 1;
    double vmin = 0;
    for (const auto& s : samples) {
        distance.emplace_back(s.time_s - t0, s.distance_m * 100);
        speed.emplace_back(s.time_s - t0, s.speed_mps * 100);
        dmax = std::max(dmax, s.distance_m * 100);
        vmax = std::max(vmax, s.speed_mps * 100);
        vmin = std::min(vmin, s.speed_mps * 100);
    }
    const double tmax = std::max(1.0, samples.empty() ? 1.0 : samples.back().time_s - t0);
    cv::putText(img, title, cv::Point(20, 30), cv::FONT_HERSHEY_SIMPLEX, 0.65, kInk, 2, cv::LINE_AA);
    cv::putText(img,
                fmt::format("{:.0f} cm in {:.1f} s, average {:.1f} cm/s, top {:.1f} cm/s after {:.1f} s",
                            result.completed ? result.target_m * 100 : distance.empty() ? 0.0 : distance.back().y,
                            result.time_s, result.average_speed_mps * 100, result.top_speed_mps * 100,
                            result.time_to_top_speed_s),
                cv::Point(20, 58), cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
    double dmin = 0;
    for (const auto& d : distance) {
        dmin = std::min(dmin, d.y);
    }
    panel(img, cv::Rect(0, 70, 900, 340), {{distance, cv::Scalar(180, 90, 20)}}, "displacement (cm)", tmax, dmin,
          dmax * 1.1, result.completed ? result.time_s : 0);
    panel(img, cv::Rect(0, 410, 900, 340), {{speed, cv::Scalar(30, 30, 200)}}, "velocity (cm/s)", tmax, vmin, vmax * 1.2,
          result.time_to_top_speed_s);
    if (!cv::imwrite(path, img)) {
        throw std::runtime_error("cannot write plot " + path);
    }
}

void write_hold_trial_png(const std::string& path, const std::vector<HoldTrialSample>& samples, const std::string& title,
                          const std::string& summary, const std::string& unit, bool angular) {
    cv::Mat img(760, 900, CV_8UC3, cv::Scalar(255, 255, 255));
    std::vector<cv::Point2d> target;
    std::vector<cv::Point2d> measured;
    std::vector<cv::Point2d> error;
    const double t0 = samples.empty() ? 0.0 : samples.front().time_s;
    double lo = 1e300;
    double hi = -1e300;
    double emax = 0.01;
    for (const auto& s : samples) {
        const double t = s.time_s - t0;
        double e = s.measured - s.target;
        double m = s.measured;
        if (angular) {
            e = std::remainder(e, 360.0);
            m = s.target + e;  // drawn beside its target, not 360 degrees away across north
        }
        target.emplace_back(t, s.target);
        measured.emplace_back(t, m);
        error.emplace_back(t, e);
        lo = std::min({lo, s.target, m});
        hi = std::max({hi, s.target, m});
        emax = std::max(emax, std::abs(e));
    }
    if (samples.empty()) {
        lo = 0;
        hi = 1;
    }
    const double margin = std::max(0.05 * (hi - lo), 1e-3);
    const double tmax = std::max(1.0, samples.empty() ? 1.0 : samples.back().time_s - t0);
    cv::putText(img, title, cv::Point(20, 30), cv::FONT_HERSHEY_SIMPLEX, 0.65, kInk, 2, cv::LINE_AA);
    cv::putText(img, summary, cv::Point(20, 58), cv::FONT_HERSHEY_SIMPLEX, 0.5, kInk, 1, cv::LINE_AA);
    panel(img, cv::Rect(0, 70, 900, 340), {{target, cv::Scalar(150, 150, 150), 1}, {measured, cv::Scalar(180, 90, 20)}},
          "target (grey) and measured (" + unit + ")", tmax, lo - margin, hi + margin, 0);
    panel(img, cv::Rect(0, 410, 900, 340), {{error, cv::Scalar(30, 30, 200)}}, "measured - target (" + unit + ")", tmax,
          -emax * 1.1, emax * 1.1, 0);
    if (!cv::imwrite(path, img)) {
        throw std::runtime_error("cannot write plot " + path);
    }
}

void write_series_png(const std::string& path, const std::string& title, const std::vector<PlotSeries>& series) {
    const int panel_h = 300;
    cv::Mat img(60 + panel_h * static_cast<int>(std::max<std::size_t>(series.size(), 1)), 900, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(img, title, cv::Point(20, 30), cv::FONT_HERSHEY_SIMPLEX, 0.65, kInk, 2, cv::LINE_AA);
    double tmax = 1.0;
    for (const auto& s : series) {
        for (const auto& [t, v] : s.points) {
            tmax = std::max(tmax, t);
        }
    }
    for (std::size_t i = 0; i < series.size(); ++i) {
        std::vector<cv::Point2d> points;
        double lo = 1e300;
        double hi = -1e300;
        for (const auto& [t, v] : series[i].points) {
            points.emplace_back(t, v);
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
        if (points.empty()) {
            lo = 0;
            hi = 1;
        }
        const double margin = std::max(0.05 * (hi - lo), 1e-3);
        panel(img, cv::Rect(0, 50 + panel_h * static_cast<int>(i), 900, panel_h), {{points, cv::Scalar(180, 90, 20)}},
              series[i].name, tmax, lo - margin, hi + margin, 0);
    }
    if (!cv::imwrite(path, img)) {
        throw std::runtime_error("cannot write plot " + path);
    }
}

void write_trial_csv(const std::string& path, const std::vector<TrialSample>& samples) {
    std::ofstream out(path);
    if (!out) {
        throw std::runtime_error("cannot write " + path);
    }
    out << "time_s,distance_cm,velocity_cm_s\n";
    const double t0 = samples.empty() ? 0.0 : samples.front().time_s;
    for (const auto& s : samples) {
        out << fmt::format("{:.3f},{:.2f},{:.2f}\n", s.time_s - t0, s.distance_m * 100, s.speed_mps * 100);
    }
}

}  // namespace tritonz::cli
