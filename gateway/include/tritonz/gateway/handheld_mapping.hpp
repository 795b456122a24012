#pragma once
// What the handheld's buttons mean. The handheld sends the state of every button at 20 Hz;
// HandheldMapping turns each state into the pilot command of that instant, and the press and
// release edges into one-shot actions (arm, disarm, gain steps, gripper stop on release).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tritonz/common/config.hpp"

namespace tritonz::gateway {

enum class ButtonAction {
    Forward, Back, Port, Starboard, Up, Down, YawLeft, YawRight,
    Arm, Disarm, GripperOpen, GripperClose, GainUp, GainDown, DepthHold, HeadingHold
};
inline constexpr std::size_t kButtonActions = 16;
std::string action_key(ButtonAction a);  // its key in the config, "gripper_open"

struct MappingConfig {
    // The handheld's button bit (0-15) of each action, or -1 for none.
    std::array<int, kButtonActions> bit{};
    double start_gain = 0.5;
    double gain_step = 0.1;
    double min_gain = 0.1;
};
// Reads the `buttons:` and `gain:` sections; two actions on one bit is a config error.
MappingConfig load_mapping(const ConfigSection& root);
MappingConfig default_mapping();

enum class GripperDrive { None, Open, Close, Stop };

// One button state, translated.
struct HandheldIntent {
    float surge = 0, sway = 0, heave = 0, yaw = 0;  // -1, 0 or 1 (opposite buttons cancel)
    float gain = 0;
    bool arm = false;     // pressed now (rising edge)
    bool disarm = false;  // pressed now; wins over arm
    GripperDrive gripper = GripperDrive::None;  // Open/Close while held, Stop once on release
    bool gain_changed = false;
    bool toggle_depth_hold = false;    // pressed now: the depth (heading) hold on or off
    bool toggle_heading_hold = false;
};

// Propulsion's modes, as the hold buttons see them.
enum class HoldMode { Manual, DepthHold, HeadingHold, Stabilize };
// What the hold buttons ask for from `now`: each toggles its own axis and keeps the other's
// (depth hold pressed in HEADING_HOLD gives STABILIZE, in STABILIZE gives HEADING_HOLD).
HoldMode toggled(HoldMode now, bool depth, bool heading);

class HandheldMapping {
public:
    explicit HandheldMapping(MappingConfig config);
    HandheldIntent translate(std::uint16_t buttons);
    // A new connection (LinkQuality's fresh start): the next state is a baseline, so a button
    // held through the outage or the reboot is not a press (no arm from a button that was down
    // before), and the gain is back at its start value, as the pilot was told it is.
    void start_afresh();
    double gain() const { return gain_; }

private:
    bool down(std::uint16_t buttons, ButtonAction a) const;
    bool pressed(std::uint16_t buttons, ButtonAction a) const;
    bool released(std::uint16_t buttons, ButtonAction a) const;

    MappingConfig config_;
    double gain_;
    std::optional<std::uint16_t> previous_;
};

}  // namespace tritonz::gateway
