#pragma once
// How far a peer's clock is from ours, and how late a sample is, from the (sender's stamp, our
// arrival stamp) pairs we already receive: no synchronised clocks, no extra traffic. The fastest
// sample of a window has the smallest `arrival - stamp`; that floor is the clock offset plus the
// shortest one-way delay, so `-floor` estimates the offset (to within that delay) and
// `delta - floor` is how much longer than the fastest sample this one took, whatever the clocks.

#include <cstdint>
#include <optional>

#include "tritonz/common/clock.hpp"

namespace tritonz {

class ClockOffsetEstimator {
public:
    // The floor is the minimum over the last one to two `window`s, so it follows a stepped clock
    // within two windows.
    explicit ClockOffsetEstimator(Duration window = std::chrono::seconds(5)) : window_(window) {}

    // `source_ns`: the peer's realtime stamp; `arrival_ns`: this host's realtime at arrival;
    // `now`: this host's monotonic time, which paces the windows.
    void add(std::int64_t source_ns, std::int64_t arrival_ns, TimePoint now);
    // The peer's clock minus this host's, in ns (peer ahead: positive); empty before any sample.
    std::optional<std::int64_t> offset_ns() const;
    // How much longer than the window's fastest sample this one took, >= 0; empty before any.
    std::optional<std::int64_t> excess_delay_ns(std::int64_t source_ns, std::int64_t arrival_ns) const;

private:
    Duration window_;
    TimePoint window_start_{};
    bool started_ = false;
    std::optional<std::int64_t> current_min_, previous_min_;
    std::optional<std::int64_t> floor() const;
};

}  // namespace tritonz
