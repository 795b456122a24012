#include "tritonz/video/quality_adapter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace tritonz::video {

std::vector<VideoLevel> make_ladder(const VideoLevel& c, int low_quality) {
    std::vector<VideoLevel> l{c};
    if (low_quality < c.jpeg_quality) {
        l.push_back({c.width, c.height, c.fps, low_quality});
    }
    const int q = std::min(c.jpeg_quality, low_quality);
    if (c.width >= 320 && c.height >= 240) {  // JPEG blocks are 8 px: halve only what stays usable
        l.push_back({c.width / 2 / 8 * 8, c.height / 2 / 8 * 8, c.fps, q});
    }
    if (c.fps >= 10) {
        l.push_back({l.back().width, l.back().height, c.fps / 2, q});
    }
    return l;
}

double ReceiverReport::bad_pct() const {
    const double expected = static_cast<double>(received) + lost;
    return expected > 0 ? 100.0 * (lost + late) / expected : 0.0;
}

QualityAdapter::QualityAdapter(std::vector<VideoLevel> ladder, AdaptationParams params)
    : ladder_(std::move(ladder)), params_(params) {
    if (ladder_.empty()) {
        throw std::invalid_argument("a quality ladder needs at least one level");
    }
}

bool QualityAdapter::on_report(const ReceiverReport& r, TimePoint now) {
    if (r.received + r.lost == 0) {
        return false;  // nothing was sent its way: no evidence either way
    }
    const double bad = r.bad_pct();
    last_bad_[r.receiver] = {bad, now};
    if (bad < params_.step_down_pct) {
        return tick(now);
    }
    good_since_.reset();
    if (level_ + 1 >= levels() || (last_down_ && now - *last_down_ < params_.hold)) {
        return false;
    }
    ++level_;
    last_down_ = now;
    reason_ = fmt::format("{} lost or got late {:.0f} % of frames", r.receiver, bad);
    return true;
}

bool QualityAdapter::tick(TimePoint now) {
    std::erase_if(last_bad_, [&](const auto& kv) { return now - kv.second.second > params_.report_stale; });
    const bool all_good = !last_bad_.empty() && std::all_of(last_bad_.begin(), last_bad_.end(), [&](const auto& kv) {
        return kv.second.first < params_.step_up_pct;
    });
    if (!all_good) {
        if (last_bad_.empty() || std::any_of(last_bad_.begin(), last_bad_.end(),
                                             [&](const auto& kv) { return kv.second.first >= params_.step_up_pct; })) {
            good_since_.reset();
        }
        return false;
    }
    if (!good_since_) {
        good_since_ = now;
    }
    if (level_ == 0 || now - *good_since_ < params_.recover) {
        return false;
    }
    --level_;
    good_since_ = now;  // the next step up waits its own full recovery time
    reason_ = level_ == 0 ? "configured setting" : "frames flow again: one step back up";
    return true;
}

}  // namespace tritonz::video
