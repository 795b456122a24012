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
    std::string text = fmt::format("{} in control: {:<9}", seen->armed ? "ARMED   " : "disarmed", seen->in_control);
    if (seen->failsafe) {
        text += " FAILSAFE " + seen->failsafe_reason;
    }
    if (seen->armed && std::abs(seen->gain - requested_gain) > 0.005) {
        text += fmt::format(" gain applied {:.2f}", seen->gain);
    }
    return text;
}

std::string TeleopScreen::answer_text(TimePoint now) const {
    return !answer_.empty() && now - answered_at_ < kAnswerShownFor ? answer_ : std::string{};
}

}  // namespace tritonz::cli
