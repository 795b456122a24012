#pragma once
// A condition that must hold for a while before it counts, and its opposite for a while before
// it stops counting: a leak probe's splash, a battery voltage dipping under a thruster surge, a
// sensor's one bad read must not disarm the vehicle, and an alarm must not flicker at its edge.
// Time comes from the caller (tested against a fake clock).

#include <optional>

#include "tritonz/common/clock.hpp"

namespace tritonz {

class Debounced {
public:
    Debounced(Duration set_after, Duration clear_after) : set_after_(set_after), clear_after_(clear_after) {}

    // `set`: the raw condition holds now; `clear`: its release condition holds now (for a plain
    // flag, !set; for a threshold, beyond the hysteresis band). Neither: the timers restart.
    bool update(bool set, bool clear, TimePoint now) {
        if (!active_) {
            clear_since_.reset();
            if (!set) {
                set_since_.reset();
            } else if (!set_since_) {
                set_since_ = now;
            }
            if (set_since_ && now - *set_since_ >= set_after_) {
                active_ = true;
                set_since_.reset();
            }
        } else {
            set_since_.reset();
            if (!clear) {
                clear_since_.reset();
            } else if (!clear_since_) {
                clear_since_ = now;
            }
            if (clear_since_ && now - *clear_since_ >= clear_after_) {
                active_ = false;
                clear_since_.reset();
            }
        }
        return active_;
    }
    bool update(bool raw, TimePoint now) { return update(raw, !raw, now); }
    bool active() const { return active_; }
    void reset() { active_ = false; set_since_.reset(); clear_since_.reset(); }

private:
    Duration set_after_;
    Duration clear_after_;
    bool active_ = false;
    std::optional<TimePoint> set_since_;
    std::optional<TimePoint> clear_since_;
};

}  // namespace tritonz
