#pragma once
// The latest sample of one topic and how long ago it arrived, for views that show the vehicle
// (tritonz status, the gripper verb, the web page): a value older than its topic's period is
// not the present state, and a view must be able to say so.

#include <chrono>
#include <mutex>
#include <optional>

#include "tritonz/common/clock.hpp"
#include "tritonz/runtime/participant.hpp"

namespace tritonz {

template <class T>
class Latest {
public:
    template <class Spec>
    Latest(Participant& p, const Spec& spec) {
        reader_ = p.make_reader(spec, [this](const T& sample) {
            std::lock_guard lock(mutex_);
            value_ = sample;
            at_ = std::chrono::steady_clock::now();
        });
    }
    std::optional<T> value() const {
        std::lock_guard lock(mutex_);
        return value_;
    }
    std::optional<Duration> age() const {
        std::lock_guard lock(mutex_);
        if (!value_) {
            return std::nullopt;
        }
        return std::chrono::duration_cast<Duration>(std::chrono::steady_clock::now() - at_);
    }
    // A writer is matched but nothing has arrived yet: a one-shot view that prints now would
    // call "not heard" what is merely slower (1 Hz topics) than its discovery.
    bool pending() const { return reader_.matched_writers() > 0 && !value(); }

private:
    mutable std::mutex mutex_;
    std::optional<T> value_;
    std::chrono::steady_clock::time_point at_;
    Reader<T> reader_;  // last: destroyed first, so no callback runs against what is gone
};

}  // namespace tritonz
