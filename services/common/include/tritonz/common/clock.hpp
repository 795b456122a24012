#pragma once
// Time as an injected dependency, so control logic (failsafe timeouts, slew limits, physics
// stepping) is tested against a fake clock instead of sleeps.

#include <chrono>
#include <cstdint>
#include <mutex>

namespace tritonz {

using Duration = std::chrono::nanoseconds;
using TimePoint = std::chrono::nanoseconds;  // since an arbitrary, monotonic epoch

class Clock {
public:
    virtual ~Clock() = default;
    virtual TimePoint now() const = 0;
    virtual void sleep_until(TimePoint t) = 0;
};

class SteadyClock final : public Clock {
public:
    TimePoint now() const override;
    void sleep_until(TimePoint t) override;
};

// Time moves only when a test says so; sleep_until jumps straight to the target.
class FakeClock final : public Clock {
public:
    explicit FakeClock(TimePoint start = TimePoint{0}) : now_(start) {}
    TimePoint now() const override;
    void sleep_until(TimePoint t) override;
    void advance(Duration d);
    void set(TimePoint t);

private:
    mutable std::mutex mutex_;
    TimePoint now_;
};

// A fixed-rate loop's pacing on any Clock. Ticks are absolute, so the rate does not drift with
// the loop's own work; after a long stall it starts afresh instead of racing to catch up.
class Ticker {
public:
    Ticker(Clock& clock, Duration period) : clock_(clock), period_(period), next_(clock.now()) {}
    void wait_next();

private:
    Clock& clock_;
    Duration period_;
    TimePoint next_;
};

// CLOCK_REALTIME in nanoseconds: the source stamp in every sample header, comparable across hosts.
std::uint64_t realtime_ns();

inline double to_seconds(Duration d) { return std::chrono::duration<double>(d).count(); }
inline Duration from_seconds(double s) {
    return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}

}  // namespace tritonz
