#pragma once
// The gripper logic, free of DDS and hardware. Position 0 is closed (jaws together), 1 open.
//
// - Press and hold: a command moves the gripper only while it keeps arriving; when commands stop
//   for the command timeout, the gripper stops where it is and keeps that pulse, so it never lets
//   go of what it holds.
// - Speed: the servo is sent along a ramp no faster than the configured limit (a hobby servo
//   otherwise slams to its target at full speed).
// - End stops: the pulse never leaves [closed_us, open_us].
// - Force: a hobby servo has no force sensor; it squeezes in proportion to how far past the
//   jaws' real position it is sent. With position feedback, the ramp is never more than
//   force_limit_us past where the jaws are, and a close that stops short of closed for
//   stall_time is reported as stalled (an object in the jaws). Without feedback the position is
//   the ramp itself, and nothing can be detected.
// Time comes from the caller; every timing is tested against a fake clock.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/config.hpp"

namespace tritonz::manipulation {

enum class Action { Stop, Open, Close, Position };  // mirrors msg::GripperAction

struct GripperParams {
    std::uint16_t closed_us = 1100;  // jaws together
    std::uint16_t open_us = 1900;    // fully open
    double max_speed = 0.5;          // position per second, the ramp's limit
    std::uint16_t force_limit_us = 100;
    Duration command_timeout = std::chrono::milliseconds(500);
    Duration stall_time = std::chrono::milliseconds(300);
    double end_tolerance = 0.02;     // within this of 0 or 1 counts as at the end stop
    double start_position = 1.0;     // where the servo is sent at start when nothing says better

    std::uint16_t pulse_for(double position) const;  // clamped to the end stops
    double position_for(std::uint16_t pulse_us) const;
    bool at_end_stop(double position) const { return position <= end_tolerance || position >= 1.0 - end_tolerance; }
};

// Reads the `servo` and `control` parts of manipulation.yaml.
GripperParams load_gripper_params(const ConfigSection& root);

struct GripperCommandIn {
    Action action = Action::Stop;
    double position = 0;  // [0, 1], with Action::Position
    double speed = 0;     // [0, 1] of max_speed; 0: max_speed
    int source = 0;       // PilotSource value, reported back in the state
};

struct GripperStatus {
    double position = 0;  // measured with feedback, else the ramp
    double target = 0;
    double commanded = 0;  // the ramp: where the servo is being sent
    std::uint16_t pulse_us = 0;
    bool moving = false;
    bool stalled = false;
    bool at_end_stop = false;
    bool feedback = false;
    int source = 0;  // 0 (NONE) when no command is live
    std::uint32_t rejected_commands = 0;
};

class GripperController {
public:
    // `resume_pulse_us`: the pulse the servo carries already (read back from the PWM device after
    // a restart); the gripper starts holding exactly there. Else it starts at start_position.
    GripperController(GripperParams params, std::optional<std::uint16_t> resume_pulse_us = std::nullopt);

    // False, and counted, for a NaN or out-of-range value or an unknown action; never applied.
    bool on_command(const GripperCommandIn& command, TimePoint now);
    // A measured jaw position (the sim backend; a servo with a feedback wire would give the same).
    void on_feedback(double position, TimePoint now);
    // Advances the ramp and timeouts to `now`.
    const GripperStatus& update(TimePoint now);

    const GripperStatus& status() const { return status_; }
    const GripperParams& params() const { return params_; }

private:
    GripperParams params_;
    GripperStatus status_;
    double speed_ = 0;  // of the live command
    TimePoint last_command_{0};
    bool command_live_ = false;
    std::optional<TimePoint> last_update_;
    std::optional<double> measured_;
    std::optional<std::pair<TimePoint, double>> press_start_;  // when pressing began, and the jaws' position then
};

}  // namespace tritonz::manipulation
