#pragma once
// Keyboard to pilot command, for `tritonz teleop`. A terminal reports key presses, never
// releases: a key counts as held while its auto-repeat keeps coming, and as released when the
// repeats stop. Plain logic on an injected clock, so the hold/release timing is unit-tested.

#include <array>
#include <optional>
#include <string>

#include "tritonz/common/clock.hpp"

namespace tritonz::cli {

struct TeleopCommand {
    double surge = 0, sway = 0, heave = 0, yaw = 0;
    double gain = 0.5;
};

enum class TeleopAction { None, Arm, Disarm, Quit, ModeManual, ModeDepthHold, ModeHeadingHold, ModeStabilize };
enum class GripperKey { Released, Open, Close };  // o / c held: press-and-hold, like the sticks

class TeleopKeys {
public:
    // Before auto-repeat starts, terminals wait about 0.25-0.6 s; once it runs, presses come every ~30 ms.
    static constexpr Duration kFirstHold = std::chrono::milliseconds(600);
    static constexpr Duration kRepeatHold = std::chrono::milliseconds(150);
    static constexpr double kGainStep = 0.1;

    // Feeds one key press; returns an action for the non-motion keys.
    TeleopAction press(char key, TimePoint now);
    // The action of a non-motion key (x arm, space disarm, Esc quit, 1-4 the modes), else None:
    // the keys every teleop surface keeps, the gamepad's included.
    static TeleopAction action(char key);
    // The command from the keys held at `now`: neutral once every key is released.
    TeleopCommand command(TimePoint now) const;
    // The gripper key held at `now`; both at once cancel out.
    GripperKey gripper(TimePoint now) const;
    double gain() const { return gain_; }
    static std::string help();

private:
    struct KeyState {
        std::optional<TimePoint> first;
        std::optional<TimePoint> last;
        bool repeating = false;
    };
    bool held(const KeyState& k, TimePoint now) const;
    std::array<KeyState, 256> keys_{};
    double gain_ = 0.5;
};

}  // namespace tritonz::cli
