#pragma once
// Which stick and button of a gamepad does what, for `tritonz teleop --gamepad` and the web page.
// Pads are named in SDL's GameController layout (the Xbox-style names SDL's controller database
// maps every common pad to); the page translates them to the browser's "standard" layout.
// Loaded from YAML with the project's strict config rules, so a typo is an error, not a default.

#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "tritonz/common/config.hpp"

namespace tritonz::cli {

// In SDL_GameControllerAxis order, with SDL's names.
inline constexpr std::array<std::string_view, 6> kPadAxisNames{"leftx", "lefty", "rightx", "righty", "lefttrigger", "righttrigger"};
// In SDL_GameControllerButton order (the 15 every pad has), with SDL's names.
inline constexpr std::array<std::string_view, 15> kPadButtonNames{
    "a", "b", "x", "y", "back", "guide", "start", "leftstick", "rightstick", "leftshoulder", "rightshoulder",
    "dpup", "dpdown", "dpleft", "dpright"};
inline constexpr int kPadAxes = static_cast<int>(kPadAxisNames.size());
inline constexpr int kPadButtons = static_cast<int>(kPadButtonNames.size());
inline constexpr int kFirstTrigger = 4;  // axes from here on rest at 0 and reach 1 (sticks: -1..1)

// A name's place in one of the tables above (its SDL enum value), or -1.
inline int pad_name_index(std::string_view name, const auto& names) {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

inline constexpr std::array<std::string_view, 4> kDriveAxisNames{"surge", "sway", "heave", "yaw"};

enum class PadFunction { Arm, Disarm, GripperOpen, GripperClose, GainUp, GainDown, Centre, Manual, DepthHold, HeadingHold, Stabilize };
inline constexpr std::array<std::string_view, 11> kPadFunctionNames{
    "arm", "disarm", "gripper_open", "gripper_close", "gain_up", "gain_down", "centre", "manual", "depth_hold", "heading_hold", "stabilize"};

struct AxisMapping {
    int axis = 0;           // index into kPadAxisNames
    bool invert = false;    // applied to the pad's value first
    double deadband = 0.08; // |value| up to this is centre; beyond it the output starts from 0
    double expo = 0.3;      // 0 linear .. 1 cubic: fine control near centre, full at the end
};

// The stick value after inversion, dead band and expo, in [-1, 1].
double shape_axis(double raw, const AxisMapping& m);

struct GamepadMapping {
    std::array<AxisMapping, 4> drive{};          // surge, sway, heave, yaw
    std::array<int, kPadFunctionNames.size()> buttons{};  // a pad button per function, -1 for none
    double gain_step = 0.1;                       // per shoulder press, as teleop's +/-
    double initial_gain = 0.5;
    std::string origin = "built-in defaults";     // where it was read from, for --show-mapping

    int button(PadFunction f) const { return buttons[static_cast<std::size_t>(f)]; }

    // ArduSub's layout as QGroundControl sets it up: left stick heave and yaw, right stick surge
    // and sway; start arms, back disarms, the shoulders step the gain.
    static GamepadMapping defaults();
    // Throws ConfigError ("file:line: key: reason") for anything unknown, out of range or doubly used.
    static GamepadMapping load(const std::string& path);
    // `path` if given; else the user's ($XDG_CONFIG_HOME or ~/.config)/tritonz/gamepad.yaml, then
    // /etc/tritonz/gamepad.yaml, whichever exists first; else the defaults.
    static GamepadMapping find(const std::string& path);
    // As a gamepad.yaml would say it (what --show-mapping prints, and a file to start from).
    std::string yaml() const;
    // For the web page: {"axes": {"surge": {"axis": "righty", ...}}, "buttons": {"arm": "start", ...}, ...}.
    std::string json() const;
};

}  // namespace tritonz::cli
