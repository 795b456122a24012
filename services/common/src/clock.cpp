#include "tritonz/common/clock.hpp"

#include <thread>

namespace tritonz {

TimePoint SteadyClock::now() const {
    return std::chrono::duration_cast<TimePoint>(std::chrono::steady_clock::now().time_since_epoch());
}

void SteadyClock::sleep_until(TimePoint t) {
    std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(t)));
}

TimePoint FakeClock::now() const {
    std::lock_guard lock(mutex_);
    return now_;
}

void FakeClock::sleep_until(TimePoint t) {
    std::lock_guard lock(mutex_);
    if (t > now_) {
        now_ = t;
    }
}

void FakeClock::advance(Duration d) {
    std::lock_guard lock(mutex_);
    now_ += d;
}

void FakeClock::set(TimePoint t) {
    std::lock_guard lock(mutex_);
    now_ = t;
}

void Ticker::wait_next() {
    next_ += period_;
    if (clock_.now() > next_ + 10 * period_) {
        next_ = clock_.now();
    }
    clock_.sleep_until(next_);
}

std::uint64_t realtime_ns() {
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
}

}  // namespace tritonz
