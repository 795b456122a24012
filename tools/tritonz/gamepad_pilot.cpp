#include "gamepad_pilot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tritonz::cli {

namespace {
// A pad's own rounding reaches a hair past full scale; more than this is not a stick position.
constexpr double kRangeSlack = 1e-3;
}  // namespace

GamepadPilot::GamepadPilot(GamepadMapping mapping) : mapping_(std::move(mapping)), gain_(mapping_.initial_gain) {}

std::optional<std::string> GamepadPilot::invalid(const PadReport& r) const {
    for (int i = 0; i < kPadAxes; ++i) {
        const double v = r.axes[static_cast<std::size_t>(i)];
        const double low = i >= kFirstTrigger ? 0.0 : -1.0;
        if (!std::isfinite(v) || v < low - kRangeSlack || v > 1.0 + kRangeSlack) {
            return fmt::format("axis {} reports {} (expected {} to 1)", kPadAxisNames[static_cast<std::size_t>(i)], v, low);
        }
    }
    return std::nullopt;
}

std::array<double, 4> GamepadPilot::shaped() const {
    std::array<double, 4> out{};
    for (std::size_t i = 0; i < out.size(); ++i) {
        const auto& m = mapping_.drive[i];
        out[i] = shape_axis(last_.axes[static_cast<std::size_t>(m.axis)], m);
    }
    return out;
}

bool GamepadPilot::centred() const {
    const auto s = shaped();
    return std::all_of(s.begin(), s.end(), [](double v) { return v == 0.0; });
}

PadPhase GamepadPilot::phase(TimePoint now) const {
    if (phase_ != PadPhase::Absent && (!last_report_ || now - *last_report_ > kSilentAfter)) {
        return PadPhase::Absent;
    }
    return phase_;
}

std::vector<TeleopAction> GamepadPilot::report(const PadReport& r, TimePoint now) {
    const bool fresh = phase(now) == PadPhase::Absent;
    if (fresh && last_report_ && phase_ != PadPhase::Absent) {
        log_ = fmt::format("gamepad: silent for {:.2f} s: commands stopped; it drives again from centred sticks",
                           to_seconds(now - *last_report_));
    }
    last_report_ = now;
    if (const auto why = invalid(r)) {
        if (phase_ != PadPhase::Ignored) {
            log_ = "gamepad: " + *why + ": the pad is ignored and nothing is sent until it reports valid, centred sticks";
        }
        phase_ = PadPhase::Ignored;
        return {};
    }
    if (fresh || phase_ == PadPhase::Ignored) {
        // A button held as the pad appears is not a press.
        last_.buttons = r.buttons;
        phase_ = PadPhase::WaitingForCentre;
        appeared_at_ = now;
        gripper_released_ = false;
    }
    std::vector<TeleopAction> actions;
    const auto pressed = [&](PadFunction f) {
        const int b = mapping_.button(f);
        return b >= 0 && r.buttons[static_cast<std::size_t>(b)] && !last_.buttons[static_cast<std::size_t>(b)];
    };
    last_.axes = r.axes;
    if (phase_ == PadPhase::WaitingForCentre && centred() && now - appeared_at_ >= kSettleAfter) {
        phase_ = PadPhase::Driving;
    }
    const auto up = [&](PadFunction f) {
        const int b = mapping_.button(f);
        return b < 0 || !r.buttons[static_cast<std::size_t>(b)];
    };
    if (up(PadFunction::GripperOpen) && up(PadFunction::GripperClose)) {
        gripper_released_ = true;
    }
    if (pressed(PadFunction::GainUp)) {
        gain_ = std::min(1.0, std::round((gain_ + mapping_.gain_step) * 100) / 100);
    }
    if (pressed(PadFunction::GainDown)) {
        gain_ = std::max(0.1, std::round((gain_ - mapping_.gain_step) * 100) / 100);
    }
    if (pressed(PadFunction::Centre) && phase_ == PadPhase::Driving && !centred()) {
        phase_ = PadPhase::WaitingForCentre;
        log_ = "gamepad: centre button: neutral until the sticks are centred";
    }
    const std::array<std::pair<PadFunction, TeleopAction>, 6> acts{{{PadFunction::Arm, TeleopAction::Arm},
                                                                    {PadFunction::Disarm, TeleopAction::Disarm},
                                                                    {PadFunction::Manual, TeleopAction::ModeManual},
                                                                    {PadFunction::DepthHold, TeleopAction::ModeDepthHold},
                                                                    {PadFunction::HeadingHold, TeleopAction::ModeHeadingHold},
                                                                    {PadFunction::Stabilize, TeleopAction::ModeStabilize}}};
    for (const auto& [f, a] : acts) {
        if (pressed(f)) {
            actions.push_back(a);
        }
    }
    last_.buttons = r.buttons;
    return actions;
}

void GamepadPilot::lost(const std::string& why) {
    if (phase_ != PadPhase::Absent) {
        log_ = "gamepad lost (" + why + "): commands stopped, propulsion goes neutral at its pilot timeout";
    }
    phase_ = PadPhase::Absent;
    last_report_.reset();
}

std::optional<TeleopCommand> GamepadPilot::command(TimePoint now) const {
    const auto p = phase(now);
    if (p == PadPhase::Absent || p == PadPhase::Ignored) {
        return std::nullopt;
    }
    TeleopCommand c;
    c.gain = gain_;
    if (p == PadPhase::Driving) {
        const auto s = shaped();
        c.surge = s[0];
        c.sway = s[1];
        c.heave = s[2];
        c.yaw = s[3];
    }
    return c;
}

GripperKey GamepadPilot::gripper(TimePoint now) const {
    if (phase(now) != PadPhase::Driving || !gripper_released_) {
        return GripperKey::Released;
    }
    const auto held = [&](PadFunction f) {
        const int b = mapping_.button(f);
        return b >= 0 && last_.buttons[static_cast<std::size_t>(b)];
    };
    const bool open = held(PadFunction::GripperOpen);
    const bool close = held(PadFunction::GripperClose);
    return open == close ? GripperKey::Released : open ? GripperKey::Open : GripperKey::Close;
}

std::optional<std::string> GamepadPilot::arm_refusal(TimePoint now) const {
    const auto p = phase(now);
    if (p == PadPhase::Absent || p == PadPhase::Ignored) {
        return std::string("arm refused: no valid gamepad is heard");
    }
    const auto s = shaped();
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] != 0.0) {
            return fmt::format("arm refused: the pad's {} stick is off centre ({:+.2f}); centre it first", kDriveAxisNames[i],
                               last_.axes[static_cast<std::size_t>(mapping_.drive[i].axis)]);
        }
    }
    return std::nullopt;
}

std::string GamepadPilot::text(TimePoint now) const {
    const auto s = shaped();
    const auto values = fmt::format("surge {:+.2f} sway {:+.2f} heave {:+.2f} yaw {:+.2f}", s[0], s[1], s[2], s[3]);
    switch (phase(now)) {
        case PadPhase::Absent: return "pad: NONE, commands stopped";
        case PadPhase::Ignored: return "pad: IGNORED (invalid values), commands stopped";
        case PadPhase::WaitingForCentre: return "pad: centre the sticks to drive (" + values + ")";
        case PadPhase::Driving: break;
    }
    return "pad " + values;
}

std::optional<std::string> GamepadPilot::take_log() {
    auto out = std::move(log_);
    log_.reset();
    return out;
}

}  // namespace tritonz::cli
