#pragma once
// What teleop's status line says about propulsion. Plain logic on an injected clock: the line
// never shows a state older than the staleness limit as live (a killed propulsion read "ARMED"
// for 12 s), and an answer to the pilot's own arm or disarm fades instead of standing beside a
// state someone else changed since.

#include <optional>
#include <string>

#include "tritonz/common/clock.hpp"

namespace tritonz::cli {

// What propulsion said in its last status, in words.
struct PropulsionSeen {
    bool armed = false;
    bool failsafe = false;
    std::string failsafe_reason{};  // "PILOT_LOSS"
    std::string in_control{};       // "TOPSIDE 'tritonz-teleop' (strength 40)"
    double gain = 0;              // as applied: a safety action may cap the pilot's
    std::string outranked_by{};     // a stronger writer drives ("WEB 'tritonz-web' (strength 50) is in control"), or ""
    std::string armed_state_by{};   // who armed or disarmed last ("tritonz-gateway"), or ""
    std::string last_event{};       // why it stopped, until the next arm ("PILOT_LOSS: pilot input lost ..."), or ""
    std::string hold{};             // the mode and its targets ("DEPTH_HOLD 1.50 m"), "" in MANUAL
};

// Depth and heading, what a pilot looks at first after the arm state.
struct NavigationSeen {
    std::optional<double> depth_m;
    std::optional<Duration> depth_age;
    std::optional<int> heading_deg;  // 0-359, as a compass reads
    std::optional<Duration> heading_age;
    bool depth_valid = true, heading_valid = true;  // false: the sensor's last read failed
};

class TeleopScreen {
public:
    // Propulsion's status comes at 10 Hz; older than this it is not the vehicle's present state
    // (the limit `tritonz status` and the web page use).
    static constexpr Duration kStaleAfter = std::chrono::milliseconds(1500);
    static constexpr Duration kNavigationStaleAfter = std::chrono::milliseconds(1000);  // 25 and 50 Hz readings
    // An arm or disarm answer stays on the line this long.
    static constexpr Duration kAnswerShownFor = std::chrono::seconds(4);

    void answer(std::string text, TimePoint now) {
        answer_ = std::move(text);
        answered_at_ = now;
    }
    // The propulsion part of the line; `age`: how long ago that status arrived.
    std::string propulsion_text(const std::optional<PropulsionSeen>& seen, std::optional<Duration> age,
                                double requested_gain) const;
    // "depth 1.23 m hdg 045"; each STALE past kNavigationStaleAfter, "no depth" where nothing publishes it.
    static std::string navigation_text(const NavigationSeen& nav);
    // The last answer while it is fresh, else "".
    std::string answer_text(TimePoint now) const;

private:
    std::string answer_;
    TimePoint answered_at_{};
};

}  // namespace tritonz::cli
