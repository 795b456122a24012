#include "teleop_keys.hpp"

#include <algorithm>
#include <cctype>

namespace tritonz::cli {

std::string TeleopKeys::help() {
    return "w/s surge  a/d yaw  q/e sway  r/f up/down  o/c gripper open/close  +/- gain  x arm  space disarm  Esc quit\n"
           "1 manual  2 depth hold  3 heading hold  4 stabilize (in a hold, r/f and a/d move its target)";
}

TeleopAction TeleopKeys::action(char key) {
    switch (std::tolower(static_cast<unsigned char>(key))) {
        case 'x': return TeleopAction::Arm;
        case ' ': return TeleopAction::Disarm;
        case 27: return TeleopAction::Quit;
        case '1': return TeleopAction::ModeManual;
        case '2': return TeleopAction::ModeDepthHold;
        case '3': return TeleopAction::ModeHeadingHold;
        case '4': return TeleopAction::ModeStabilize;
        default: return TeleopAction::None;
    }
}

TeleopAction TeleopKeys::press(char key, TimePoint now) {
    if (const auto a = action(key); a != TeleopAction::None) {
        return a;
    }
    const auto c = static_cast<unsigned char>(std::tolower(static_cast<unsigned char>(key)));
    switch (c) {
        case '+':
        case '=': gain_ = std::min(1.0, gain_ + kGainStep); return TeleopAction::None;
        case '-':
        case '_': gain_ = std::max(0.1, gain_ - kGainStep); return TeleopAction::None;
        default: break;
    }
    auto& k = keys_[c];
    if (k.last && now - *k.last <= kFirstHold) {
        k.repeating = true;
    } else {
        k.first = now;
        k.repeating = false;
    }
    k.last = now;
    return TeleopAction::None;
}

bool TeleopKeys::held(const KeyState& k, TimePoint now) const {
    return k.last && now - *k.last <= (k.repeating ? kRepeatHold : kFirstHold);
}

TeleopCommand TeleopKeys::command(TimePoint now) const {
    const auto axis = [&](char plus, char minus) {
        return (held(keys_[static_cast<unsigned char>(plus)], now) ? 1.0 : 0.0) -
               (held(keys_[static_cast<unsigned char>(minus)], now) ? 1.0 : 0.0);
    };
    TeleopCommand c;
    c.surge = axis('w', 's');
    c.yaw = axis('d', 'a');
    c.sway = axis('e', 'q');
    c.heave = axis('f', 'r');  // + is down
    c.gain = gain_;
    return c;
}

GripperKey TeleopKeys::gripper(TimePoint now) const {
    const bool open = held(keys_['o'], now);
    const bool close = held(keys_['c'], now);
    return open == close ? GripperKey::Released : open ? GripperKey::Open : GripperKey::Close;
}

}  // namespace tritonz::cli
