#include "tritonz/gateway/link_quality.hpp"

namespace tritonz::gateway {

bool LinkQuality::on_frame(TimePoint now, std::uint16_t seq, std::optional<int> rssi_dbm) {
    const auto r = sequence_.observe(seq);
    if (!r.fresh()) {
        ++old_;
        return false;
    }
    ++received_;
    lost_ += r.lost;
    arrivals_.push_back({now, r.lost});
    last_frame_ = now;
    if (rssi_dbm) {
        rssi_ = rssi_dbm;
    }
    prune(now);
    return true;
}

void LinkQuality::prune(TimePoint now) {
    while (!arrivals_.empty() && now - arrivals_.front().at > window_) {
        arrivals_.pop_front();
    }
}

LinkSnapshot LinkQuality::snapshot(TimePoint now) {
    prune(now);
    LinkSnapshot s;
    s.frames_received = received_;
    s.frames_lost = lost_;
    s.old_frames = old_;
    s.rssi_dbm = rssi_;
    if (last_frame_) {
        s.last_frame_age = now - *last_frame_;
        s.connected = connected(now);
    }
    if (!arrivals_.empty()) {
        double lost = 0;
        for (const auto& a : arrivals_) {
            lost += a.lost_before;
        }
        s.loss_pct = 100.0 * lost / (lost + static_cast<double>(arrivals_.size()));
    }
    if (!s.connected) {
        s.loss_pct = 100.0;
    }
    return s;
}

}  // namespace tritonz::gateway
