#include "tritonz/common/clock_offset.hpp"

#include <algorithm>

namespace tritonz {

void ClockOffsetEstimator::add(std::int64_t source_ns, std::int64_t arrival_ns, TimePoint now) {
    if (!started_) {
        started_ = true;
        window_start_ = now;
    } else if (now - window_start_ >= window_) {
        // A whole window without samples leaves nothing worth keeping from before it.
        previous_min_ = now - window_start_ >= 2 * window_ ? std::nullopt : current_min_;
        current_min_.reset();
        window_start_ = now;
    }
    const std::int64_t delta = arrival_ns - source_ns;
    current_min_ = current_min_ ? std::min(*current_min_, delta) : delta;
}

std::optional<std::int64_t> ClockOffsetEstimator::floor() const {
    if (current_min_ && previous_min_) return std::min(*current_min_, *previous_min_);
    return current_min_ ? current_min_ : previous_min_;
}

std::optional<std::int64_t> ClockOffsetEstimator::offset_ns() const {
    const auto f = floor();
    if (!f) return std::nullopt;
    return -*f;
}

std::optional<std::int64_t> ClockOffsetEstimator::excess_delay_ns(std::int64_t source_ns, std::int64_t arrival_ns) const {
    const auto f = floor();
    if (!f) return std::nullopt;
    return std::max<std::int64_t>(0, arrival_ns - source_ns - *f);
}

}  // namespace tritonz
