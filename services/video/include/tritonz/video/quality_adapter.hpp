#pragma once
// Steps the video down when receivers lose frames or get them late, and back up when they flow
// again: JPEG quality first (cheapest to lose), then resolution, then rate. Pure: fed receiver
// reports and a time, so a fake clock tests it.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tritonz/common/clock.hpp"

namespace tritonz::video {

struct VideoLevel {
    int width;
    int height;
    double fps;
    int jpeg_quality;
};

// Level 0 is the configured setting; each next level gives up one more thing.
std::vector<VideoLevel> make_ladder(const VideoLevel& configured, int low_quality);

struct AdaptationParams {
    double step_down_pct = 10;  // lost + late share of frames, in any one receiver's report
    double step_up_pct = 2;     // every receiver under this ...
    Duration recover = std::chrono::seconds(5);  // ... for this long: one level up
    Duration hold = std::chrono::seconds(2);     // at least this between two steps down
    Duration report_stale = std::chrono::seconds(3);  // a receiver not heard this long is gone
};

struct ReceiverReport {
    std::string receiver;
    std::uint32_t received = 0;
    std::uint32_t lost = 0;
    std::uint32_t late = 0;
    double bad_pct() const;
};

class QualityAdapter {
public:
    QualityAdapter(std::vector<VideoLevel> ladder, AdaptationParams params);
    // Each returns true when the level changed.
    bool on_report(const ReceiverReport& r, TimePoint now);
    bool tick(TimePoint now);

    int level() const { return level_; }
    int levels() const { return static_cast<int>(ladder_.size()); }
    const VideoLevel& current() const { return ladder_[static_cast<std::size_t>(level_)]; }
    const std::string& reason() const { return reason_; }

private:
    std::vector<VideoLevel> ladder_;
    AdaptationParams params_;
    int level_ = 0;
    std::string reason_ = "configured setting";
    std::optional<TimePoint> last_down_;
    std::optional<TimePoint> good_since_;
    std::map<std::string, std::pair<double, TimePoint>> last_bad_;  // per receiver: bad %, when
};

}  // namespace tritonz::video
