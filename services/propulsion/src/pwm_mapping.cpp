#include "tritonz/propulsion/pwm_mapping.hpp"

#include <algorithm>
#include <cmath>

namespace tritonz::propulsion {

std::uint16_t effort_to_pwm(double effort, const PwmRange& range, bool reverse) {
    if (!std::isfinite(effort) || std::abs(effort) < range.dead_band) {
        return range.neutral_us;
    }
    effort = std::clamp(reverse ? -effort : effort, -1.0, 1.0);
    const double span = effort > 0 ? range.max_us - range.neutral_us : range.neutral_us - range.min_us;
    return static_cast<std::uint16_t>(std::lround(range.neutral_us + effort * span));
}

}  // namespace tritonz::propulsion
