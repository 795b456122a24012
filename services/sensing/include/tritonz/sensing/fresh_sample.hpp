#pragma once
// The latest sample a sim backend was fed, and whether it is fresh on the node's clock: a
// simulator that stopped must read as a sensor that stopped, not as its last value.

#include <mutex>
#include <optional>

#include "tritonz/common/clock.hpp"

namespace tritonz::sensing {

template <class T>
class FreshSample {
public:
    FreshSample(const Clock& clock, Duration stale_after) : clock_(clock), stale_after_(stale_after) {}
    void feed(const T& s) {
        std::lock_guard lock(mutex_);
        last_ = s;
        last_at_ = clock_.now();
    }
    // Empty when nothing was fed within stale_after.
    std::optional<T> fresh() const {
        std::lock_guard lock(mutex_);
        if (!last_ || clock_.now() - last_at_ > stale_after_) {
            return std::nullopt;
        }
        return last_;
    }
    Duration stale_after() const { return stale_after_; }

private:
    const Clock& clock_;
    Duration stale_after_;
    mutable std::mutex mutex_;
    std::optional<T> last_;
    TimePoint last_at_{0};
};

}  // namespace tritonz::sensing
