#include "tritonz/gateway/link_quality.hpp"

namespace tritonz::gateway {

const char* describe(FreshStart f) {
    switch (f) {
        case FreshStart::None: return "no fresh start";
        case FreshStart::FirstFrame: return "first frame heard";
        case FreshStart::PortReopened: return "first frame since the port reopened";
        case FreshStart::AfterSilence: return "first frame after a silence";
        case FreshStart::HandheldRebooted: return "the handheld rebooted (new boot id)";
        case FreshStart::SequenceRestarted: return "the handheld's sequence restarted";
    }
    return "?";
}

FrameVerdict LinkQuality::on_frame(TimePoint now, std::uint16_t seq, std::uint8_t boot_id, std::optional<int> rssi_dbm) {
    FreshStart fresh = FreshStart::None;
    if (reopened_) {
        fresh = FreshStart::PortReopened;
    } else if (boot_id_ && boot_id != *boot_id_) {
        // A new boot id is a reboot whatever the sequence says: a handheld that starts its count
        // at 1 again would otherwise fall in the "old" window for up to 256 frames.
        fresh = FreshStart::HandheldRebooted;
    }
    if (fresh != FreshStart::None) {
        sequence_.reset();
    }
    const auto r = sequence_.observe(seq);
    if (!r.fresh()) {
        ++old_;
        return {};
    }
    if (fresh == FreshStart::None) {
        if (r.verdict == serial::SequenceTracker::Verdict::First) {
            fresh = FreshStart::FirstFrame;
        } else if (r.verdict == serial::SequenceTracker::Verdict::Restart) {
            fresh = FreshStart::SequenceRestarted;
        } else if (last_frame_ && now - *last_frame_ > silence_) {
            fresh = FreshStart::AfterSilence;
        }
    }
    if (fresh == FreshStart::HandheldRebooted || fresh == FreshStart::SequenceRestarted) {
        ++reboots_;
    }
    reopened_ = false;
    boot_id_ = boot_id;
    ++received_;
    lost_ += r.lost;
    arrivals_.push_back({now, r.lost});
    last_frame_ = now;
    if (rssi_dbm) {
        rssi_ = rssi_dbm;
    }
    prune(now);
    return {true, fresh};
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
    s.reboots = reboots_;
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
