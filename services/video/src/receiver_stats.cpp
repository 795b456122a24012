#include "tritonz/video/receiver_stats.hpp"

#include <algorithm>

namespace tritonz::video {

void ReceiverStats::on_frame(std::uint32_t seq, std::uint64_t capture_ns, std::uint64_t receipt_ns, TimePoint now) {
    if (last_seq_ && seq > *last_seq_) {
        window_.lost += seq - *last_seq_ - 1;
    } else if (last_seq_ && seq == *last_seq_) {
        return;  // a duplicate is not a frame
    }
    last_seq_ = seq;
    ++window_.received;
    const double ms = (static_cast<double>(receipt_ns) - static_cast<double>(capture_ns)) / 1e6;
    latencies_ms_.push_back(ms);
    const auto source = static_cast<std::int64_t>(capture_ns), arrival = static_cast<std::int64_t>(receipt_ns);
    delay_floor_.add(source, arrival, now);
    if (static_cast<double>(delay_floor_.excess_delay_ns(source, arrival).value_or(0)) / 1e6 > kLateMs) {
        ++window_.late;
    }
}

ReceiverWindow ReceiverStats::take() {
    ReceiverWindow w = window_;
    if (!latencies_ms_.empty()) {
        auto mid = latencies_ms_.begin() + static_cast<std::ptrdiff_t>(latencies_ms_.size() / 2);
        std::nth_element(latencies_ms_.begin(), mid, latencies_ms_.end());
        w.latency_p50_ms = *mid;
    }
    window_ = {};
    latencies_ms_.clear();
    return w;
}

}  // namespace tritonz::video
