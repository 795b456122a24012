#pragma once
// What a receiver of video/frame counts for its video/feedback reports: frames received, lost
// (gaps in the writer's sequence), late (kLateMs slower than the fastest frame of the last few
// seconds, so a camera host's clock off by any amount makes no frame late) and the median of
// capture-to-receipt, which is only meaningful where the two clocks agree.

#include <cstdint>
#include <optional>
#include <vector>

#include "tritonz/common/clock_offset.hpp"

namespace tritonz::video {

struct ReceiverWindow {
    std::uint32_t received = 0;
    std::uint32_t lost = 0;
    std::uint32_t late = 0;
    std::optional<double> latency_p50_ms;
};

class ReceiverStats {
public:
    static constexpr double kLateMs = 250;

    // `seq` is the frame header's; a lower one than the last is a restarted writer, not a loss.
    // `now`: this host's monotonic time.
    void on_frame(std::uint32_t seq, std::uint64_t capture_ns, std::uint64_t receipt_ns, TimePoint now);
    // The counts since the last take(), and a fresh window.
    ReceiverWindow take();

private:
    std::optional<std::uint32_t> last_seq_;
    ReceiverWindow window_;
    std::vector<double> latencies_ms_;
    ClockOffsetEstimator delay_floor_;
};

}  // namespace tritonz::video
