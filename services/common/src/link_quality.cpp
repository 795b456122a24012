#include "tritonz/common/link_quality.hpp"

#include <cstdlib>

namespace tritonz {

void LinkQuality::on_sample(std::uint32_t seq, std::int64_t source_ns, std::int64_t arrival_ns, TimePoint now) {
    if (!arrivals_.empty() && seq <= arrivals_.back().seq) {
        arrivals_.clear();  // the writer restarted: its sequence began again
    }
    arrivals_.push_back({now, seq});
    while (arrivals_.size() > 1 && now - arrivals_.front().at > window_) {
        arrivals_.pop_front();
    }
    last_ = now;
    offset_.add(source_ns, arrival_ns, now);
}

std::optional<double> LinkQuality::loss_pct(TimePoint now) const {
    if (lost(now)) return 100.0;
    if (arrivals_.size() < 2) return std::nullopt;
    const double sent = static_cast<double>(arrivals_.back().seq - arrivals_.front().seq + 1);
    return 100.0 * (1.0 - static_cast<double>(arrivals_.size()) / sent);
}

std::optional<Duration> LinkQuality::since_last(TimePoint now) const {
    if (!last_) return std::nullopt;
    return now - *last_;
}

bool LinkQuality::lost(TimePoint now) const { return last_ && now - *last_ > kLostAfter; }

bool LinkQuality::offset_warning() const {
    const auto o = offset_.offset_ns();
    return o && std::llabs(*o) > kOffsetWarning.count();
}

}  // namespace tritonz
