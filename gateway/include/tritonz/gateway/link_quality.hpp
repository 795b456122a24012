#pragma once
// How well the handheld's radio link is doing, from what reaches the gateway: sequence gaps
// (packets the radio lost, or frames that failed their CRC and so never counted), CRC and
// framing errors, and the RSSI the vehicle's ESP8266 reports with each packet. A frame lost to a
// CRC error shows up both as an error and as a gap in the next good frame's sequence: loss is
// taken from gaps only, so it is not counted twice.
//
// It also decides, in one place, when a frame starts afresh (PROTOCOL.md, "Starting afresh"):
// the first frame heard, the first after the port reopened, after a silence, after the handheld
// rebooted (a new boot id, or a sequence number that fits no rule). Such a frame's buttons are a
// baseline: what is down in it is held, not pressed.

#include <cstdint>
#include <deque>
#include <optional>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/serial_frame.hpp"

namespace tritonz::gateway {

enum class FreshStart { None, FirstFrame, PortReopened, AfterSilence, HandheldRebooted, SequenceRestarted };
const char* describe(FreshStart f);  // "after a silence"

struct FrameVerdict {
    bool act = false;  // false: a duplicate, a replay or a late frame, not to be acted on
    FreshStart fresh_start = FreshStart::None;
};

struct LinkSnapshot {
    bool connected = false;        // a good frame within the silence timeout
    double loss_pct = 100.0;       // over the window; 100 when nothing arrived in it
    std::optional<int> rssi_dbm;   // the latest packet's; nullopt before the first
    std::uint64_t frames_received = 0;
    std::uint64_t frames_lost = 0;  // from sequence gaps, since start
    std::uint64_t old_frames = 0;   // duplicates and replays: not acted on
    std::uint64_t reboots = 0;      // handheld reboots seen (a new boot id or a sequence restart)
    std::optional<Duration> last_frame_age;
    int quality_pct() const { return connected ? static_cast<int>(100.0 - loss_pct + 0.5) : 0; }
};

class LinkQuality {
public:
    LinkQuality(Duration window, Duration silence_timeout) : window_(window), silence_(silence_timeout) {}
    // A Buttons frame that passed its CRC, with its sequence number and boot id (0: the handheld
    // does not send one).
    FrameVerdict on_frame(TimePoint now, std::uint16_t seq, std::uint8_t boot_id, std::optional<int> rssi_dbm);
    // The port closed or reopened: the count restarts on both sides.
    void on_reopen() { reopened_ = true; }
    LinkSnapshot snapshot(TimePoint now);
    // A good frame within the silence timeout (snapshot's `connected`, without the window's work).
    bool connected(TimePoint now) const { return last_frame_ && now - *last_frame_ <= silence_; }

private:
    void prune(TimePoint now);
    struct Arrival {
        TimePoint at;
        std::uint32_t lost_before;
    };
    Duration window_;
    Duration silence_;
    serial::SequenceTracker sequence_;
    std::optional<std::uint8_t> boot_id_;
    bool reopened_ = false;
    std::deque<Arrival> arrivals_;
    std::optional<TimePoint> last_frame_;
    std::optional<int> rssi_;
    std::uint64_t received_ = 0, lost_ = 0, old_ = 0, reboots_ = 0;
};

}  // namespace tritonz::gateway
