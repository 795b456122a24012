#pragma once
// The link to the vehicle as the topside sees it, from one steady stream of samples (propulsion's
// outputs at 50 Hz): share lost over the last seconds from gaps in the writer's sequence, how
// long since the last one arrived, and the vehicle's clock offset. What a pilot needs to tell
// "the tether is bad" from "the vehicle is gone".

#include <cstdint>
#include <deque>
#include <optional>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/clock_offset.hpp"

namespace tritonz {

class LinkQuality {
public:
    // No sample for this long after samples came: the link is lost.
    static constexpr Duration kLostAfter = std::chrono::milliseconds(1500);
    // Above this, the clock offset is worth a warning (nothing in TritonZ depends on it).
    static constexpr Duration kOffsetWarning = std::chrono::seconds(1);

    explicit LinkQuality(Duration window = std::chrono::seconds(5)) : window_(window) {}

    // `seq`: the writer's header sequence; `source_ns` its stamp; `arrival_ns` this host's
    // realtime at arrival; `now` this host's monotonic time.
    void on_sample(std::uint32_t seq, std::int64_t source_ns, std::int64_t arrival_ns, TimePoint now);

    // Percent of the samples sent in the last window that did not arrive; empty before two samples.
    std::optional<double> loss_pct(TimePoint now) const;
    std::optional<Duration> since_last(TimePoint now) const;
    bool lost(TimePoint now) const;
    // The vehicle's clock minus this host's, to within the fastest one-way delay.
    std::optional<std::int64_t> clock_offset_ns() const { return offset_.offset_ns(); }
    bool offset_warning() const;

private:
    struct Arrival {
        TimePoint at;
        std::uint32_t seq;
    };
    Duration window_;
    std::deque<Arrival> arrivals_;
    std::optional<TimePoint> last_;
    ClockOffsetEstimator offset_;
};

}  // namespace tritonz
