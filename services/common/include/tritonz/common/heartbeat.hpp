#pragma once
// The main loop's proof of life, for systemd's watchdog. The watchdog is fed from a thread of its
// own (a loop at 50 Hz must not wait on a socket), and a thread that pinged regardless would hide
// exactly the stall the watchdog is there to catch: so it feeds only while the loop keeps beating.

#include <atomic>
#include <cstdint>

#include "tritonz/common/clock.hpp"

namespace tritonz {

class Heartbeat {
public:
    explicit Heartbeat(const Clock& clock) : clock_(clock), last_ns_(clock.now().count()) {}

    // Once a cycle, from the service's main loop.
    void beat() { last_ns_.store(clock_.now().count(), std::memory_order_relaxed); }
    // How long since the last beat (or since construction, before the first).
    Duration silence() const { return clock_.now() - Duration{last_ns_.load(std::memory_order_relaxed)}; }
    bool fresh(Duration max_silence) const { return silence() <= max_silence; }

private:
    const Clock& clock_;
    std::atomic<std::int64_t> last_ns_;
};

}  // namespace tritonz
