#include "tritonz/gateway/handheld_mapping.hpp"

#include <algorithm>
#include <cmath>

namespace tritonz::gateway {

namespace {
constexpr std::array<const char*, kButtonActions> kKeys{
    "forward", "back", "port", "starboard", "up", "down", "yaw_left", "yaw_right",
    "arm", "disarm", "gripper_open", "gripper_close", "gain_up", "gain_down", "depth_hold", "heading_hold"};
}

HoldMode toggled(HoldMode now, bool depth, bool heading) {
    bool d = now == HoldMode::DepthHold || now == HoldMode::Stabilize;
    bool h = now == HoldMode::HeadingHold || now == HoldMode::Stabilize;
    d = d != depth;
    h = h != heading;
    return d && h ? HoldMode::Stabilize : d ? HoldMode::DepthHold : h ? HoldMode::HeadingHold : HoldMode::Manual;
}

std::string action_key(ButtonAction a) { return kKeys[static_cast<std::size_t>(a)]; }

MappingConfig default_mapping() {
    MappingConfig c;
    for (std::size_t i = 0; i < kButtonActions; ++i) {
        c.bit[i] = static_cast<int>(i);
    }
    // Added after the first fourteen: only where the config gives them a button, so a config
    // written before them, which may use bits 14 and 15 for other actions, still loads.
    c.bit[static_cast<std::size_t>(ButtonAction::DepthHold)] = -1;
    c.bit[static_cast<std::size_t>(ButtonAction::HeadingHold)] = -1;
    return c;
}

MappingConfig load_mapping(const ConfigSection& root) {
    MappingConfig c = default_mapping();
    const auto buttons = root.section("buttons");
    std::array<std::string, 16> owner;
    for (std::size_t i = 0; i < kButtonActions; ++i) {
        c.bit[i] = static_cast<int>(buttons.integer(kKeys[i], c.bit[i], -1, 15));
        if (c.bit[i] < 0) {
            continue;
        }
        auto& who = owner[static_cast<std::size_t>(c.bit[i])];
        if (!who.empty()) {
            buttons.fail(kKeys[i], "button " + std::to_string(c.bit[i]) + " is already " + who);
        }
        who = kKeys[i];
    }
    const auto gain = root.section("gain");
    c.start_gain = gain.number("start", c.start_gain, 0.0, 1.0);
    c.gain_step = gain.number("step", c.gain_step, 0.01, 1.0);
    c.min_gain = gain.number("min", c.min_gain, 0.0, 1.0);
    if (c.start_gain < c.min_gain) {
        gain.fail("start", "below gain.min");
    }
    return c;
}

HandheldMapping::HandheldMapping(MappingConfig config) : config_(config), gain_(config.start_gain) {}

void HandheldMapping::start_afresh() {
    previous_.reset();
    gain_ = config_.start_gain;
}

bool HandheldMapping::down(std::uint16_t buttons, ButtonAction a) const {
    const int bit = config_.bit[static_cast<std::size_t>(a)];
    return bit >= 0 && (buttons >> bit & 1U) != 0;
}

bool HandheldMapping::pressed(std::uint16_t buttons, ButtonAction a) const {
    return down(buttons, a) && !(previous_ && down(*previous_, a));
}

bool HandheldMapping::released(std::uint16_t buttons, ButtonAction a) const {
    return previous_ && down(*previous_, a) && !down(buttons, a);
}

HandheldIntent HandheldMapping::translate(std::uint16_t buttons) {
    using A = ButtonAction;
    const bool fresh = !previous_;
    const auto axis = [&](A plus, A minus) {
        return static_cast<float>((down(buttons, plus) ? 1 : 0) - (down(buttons, minus) ? 1 : 0));
    };
    HandheldIntent in;
    in.surge = axis(A::Forward, A::Back);
    in.sway = axis(A::Starboard, A::Port);
    in.heave = axis(A::Down, A::Up);
    in.yaw = axis(A::YawRight, A::YawLeft);
    if (!fresh) {
        in.disarm = pressed(buttons, A::Disarm);
        in.arm = !in.disarm && !down(buttons, A::Disarm) && pressed(buttons, A::Arm);
        const double before = gain_;
        if (pressed(buttons, A::GainUp)) {
            gain_ = std::min(1.0, gain_ + config_.gain_step);
        }
        if (pressed(buttons, A::GainDown)) {
            gain_ = std::max(config_.min_gain, gain_ - config_.gain_step);
        }
        // Steps land on the step grid, not on 0.30000000000000004.
        gain_ = std::round(gain_ * 1000.0) / 1000.0;
        in.gain_changed = gain_ != before;
        in.toggle_depth_hold = pressed(buttons, A::DepthHold);
        in.toggle_heading_hold = pressed(buttons, A::HeadingHold);
    }
    const bool open = down(buttons, A::GripperOpen), close = down(buttons, A::GripperClose);
    if (open != close) {
        in.gripper = open ? GripperDrive::Open : GripperDrive::Close;
    } else if (released(buttons, A::GripperOpen) || released(buttons, A::GripperClose) || (open && close)) {
        in.gripper = GripperDrive::Stop;
    }
    in.gain = static_cast<float>(gain_);
    previous_ = buttons;
    return in;
}

}  // namespace tritonz::gateway
