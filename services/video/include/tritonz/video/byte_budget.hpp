#pragma once
// What the video writer may hand its flow controller. With KEEP_LAST 1, a frame that is still
// being sent in slices when the next is written is replaced and lost: offered more than its
// budget, a flow-controlled best-effort writer delivers nothing at all. So frames are admitted
// only while the average stays within the budget (a token bucket), and the ones held back are
// counted: they are what makes the quality step down.

#include <cstdint>

#include "tritonz/common/clock.hpp"

namespace tritonz::video {

class ByteBudget {
public:
    // `bytes_per_s` 0: no budget, every frame goes.
    explicit ByteBudget(std::uint32_t bytes_per_s, Duration burst = std::chrono::milliseconds(200));
    // True when a frame of `bytes` may be sent now (and it is charged).
    bool admit(std::size_t bytes, TimePoint now);

private:
    double rate_;
    double capacity_;
    double tokens_;
    TimePoint last_{0};
    bool started_ = false;
};

}  // namespace tritonz::video
