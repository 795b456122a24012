#include "tritonz/video/byte_budget.hpp"

#include <algorithm>

namespace tritonz::video {

ByteBudget::ByteBudget(std::uint32_t bytes_per_s, Duration burst)
    : rate_(bytes_per_s), capacity_(bytes_per_s * to_seconds(burst)), tokens_(capacity_) {}

bool ByteBudget::admit(std::size_t bytes, TimePoint now) {
    if (rate_ <= 0) {
        return true;
    }
    if (started_) {
        tokens_ = std::min(capacity_, tokens_ + rate_ * to_seconds(now - last_));
    }
    started_ = true;
    last_ = now;
    // A frame larger than the burst still goes when the bucket is full, then waits its time.
    const double cost = static_cast<double>(bytes);
    if (tokens_ < std::min(cost, capacity_)) {
        return false;
    }
    tokens_ -= cost;
    return true;
}

}  // namespace tritonz::video
