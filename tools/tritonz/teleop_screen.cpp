#include "teleop_screen.hpp"

#include <fmt/format.h>

#include <cmath>

namespace tritonz::cli {

std::string TeleopScreen::propulsion_text(const std::optional<PropulsionSeen>& seen, std::optional<Duration> age,
                                          double requested_gain) const {
    if (!seen || !age) {
        return "NO PROPULSION: no status heard";
    }
    if (*age >= kStaleAfter) {
        return fmt::format("PROPULSION LOST: no status for {:.1f} s", to_seconds(*age));
    }
    std::string text = seen->outranked_by.empty()
                           ? fmt::format("{} in control: {:<9}", seen->armed ? "ARMED   " : "disarmed", seen->in_control)
                           // This teleop's commands are not followed: the first thing the pilot must read.
                           : fmt::format("OUTRANKED: {} ({})", seen->outranked_by, seen->armed ? "ARMED" : "disarmed");
    // Someone else armed or disarmed: say who, since this pilot did not.
    if (!seen->armed_state_by.empty() && seen->armed_state_by != "tritonz-teleop") {
        text += fmt::format(" ({} by {})", seen->armed ? "armed" : "disarmed", seen->armed_state_by);
    }
    if (!seen->hold.empty()) {
        text += " " + seen->hold;
    }
    if (seen->failsafe) {
        text += " FAILSAFE " + seen->failsafe_reason;
    }
    if (!seen->armed && !seen->last_event.empty()) {
        text += " | stopped: " + seen->last_event;  // kept by propulsion until the next arm
    }
    if (seen->armed && std::abs(seen->gain - requested_gain) > 0.005) {
        text += fmt::format(" gain applied {:.2f}", seen->gain);
    }
    return text;
}

std::string TeleopScreen::navigation_text(const NavigationSeen& nav) {
    const auto part = [](const char* name, bool have, std::optional<Duration> age, bool valid, const std::string& value) {
        if (!have || !age) {
            return fmt::format("no {}", name);
        }
        if (*age >= kNavigationStaleAfter) {
            return fmt::format("{} STALE ({:.1f} s old)", name, to_seconds(*age));
        }
        return valid ? fmt::format("{} {}", name, value) : fmt::format("{} INVALID", name);
    };
    return part("depth", nav.depth_m.has_value(), nav.depth_age, nav.depth_valid, nav.depth_m ? fmt::format("{:.2f} m", *nav.depth_m) : "") +
           " " +
           part("hdg", nav.heading_deg.has_value(), nav.heading_age, nav.heading_valid,
                nav.heading_deg ? fmt::format("{:03d}", *nav.heading_deg) : "");
}

std::string TeleopScreen::answer_text(TimePoint now) const {
    return !answer_.empty() && now - answered_at_ < kAnswerShownFor ? answer_ : std::string{};
}

}  // namespace tritonz::cli
