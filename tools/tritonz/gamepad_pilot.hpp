#pragma once
// A gamepad's reports to pilot commands, for `tritonz teleop --gamepad` (the web page keeps the
// same rules in app.js). Plain logic on an injected clock:
// - no pad, or a pad not heard for kSilentAfter: nothing is sent, so propulsion's pilot timeout
//   acts as it would for any lost pilot;
// - a pad that appears (again), or after the centre button, sends neutral until every mapped stick
//   has been seen inside its dead band, and only then drives;
// - a report with a NaN or out-of-range value makes the pad ignored (nothing sent, one log line)
//   until it reports valid, centred sticks;
// - arming from the pad, or from the keyboard beside it, is refused while a stick is off centre.

#include <optional>
#include <string>
#include <vector>

#include "gamepad_mapping.hpp"
#include "teleop_keys.hpp"

namespace tritonz::cli {

struct PadReport {
    std::array<double, kPadAxes> axes{};      // sticks -1..1 (up and left negative), triggers 0..1
    std::array<bool, kPadButtons> buttons{};  // held, or pressed since the last report
};

enum class PadPhase { Absent, Ignored, WaitingForCentre, Driving };

class GamepadPilot {
public:
    // A pad polled every teleop tick (50 ms) that has not reported for this long is gone.
    static constexpr Duration kSilentAfter = std::chrono::milliseconds(250);
    // Centred sticks count only this long after the pad appeared: a pad read through HIDAPI
    // (PlayStation, Switch, Bluetooth) opens with zeros until its first input report, so a stick
    // held as it is plugged in would otherwise look centred for a tick, and then drive.
    static constexpr Duration kSettleAfter = std::chrono::milliseconds(150);

    explicit GamepadPilot(GamepadMapping mapping);

    // A report from the pad at `now`; returns the actions of buttons pressed since the last one.
    std::vector<TeleopAction> report(const PadReport& r, TimePoint now);
    // The pad went away (unplugged, or its device closed), with the reason for the log.
    void lost(const std::string& why);

    // What to publish at `now`: nothing while no valid pad is heard; neutral until the sticks were
    // seen centred; else the shaped sticks at the current gain.
    std::optional<TeleopCommand> command(TimePoint now) const;
    GripperKey gripper(TimePoint now) const;
    // Why an arm is refused now ("the pad's surge stick is off centre (+0.42)"), or nothing.
    std::optional<std::string> arm_refusal(TimePoint now) const;
    PadPhase phase(TimePoint now) const;
    double gain() const { return gain_; }
    // The pad on teleop's screen: "pad surge +0.42 sway +0.00 heave -0.10 yaw +0.00", or what stops it.
    std::string text(TimePoint now) const;
    // A line for the log, once per event (an invalid report, a loss, a fresh start); empty if none.
    std::optional<std::string> take_log();
    const GamepadMapping& mapping() const { return mapping_; }

private:
    std::optional<std::string> invalid(const PadReport& r) const;
    std::array<double, 4> shaped() const;
    bool centred() const;

    GamepadMapping mapping_;
    PadPhase phase_ = PadPhase::Absent;
    std::optional<TimePoint> last_report_;
    TimePoint appeared_at_{};
    bool gripper_released_ = false;  // both gripper buttons seen up since the pad appeared
    PadReport last_{};
    double gain_;
    std::optional<std::string> log_;
};

}  // namespace tritonz::cli
