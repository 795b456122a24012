#pragma once
// The propulsion logic, free of DDS and hardware: pilot command validation, arming, the
// pilot-input-loss failsafe, allocation, slew limiting and PWM mapping. Time comes from the
// caller, so every timeout is tested against a fake clock.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/propulsion/pwm_mapping.hpp"
#include "tritonz/propulsion/thruster_allocator.hpp"

namespace tritonz::propulsion {

enum class Source { None, Topside, Web, Handheld, Autopilot, Test };
enum class FailsafeReason { None, PilotLoss };

struct PilotInput {
    double surge = 0, sway = 0, heave = 0, yaw = 0;
    double gain = 1.0;
    Source source = Source::None;
    std::uint32_t seq = 0;
};

struct ControllerParams {
    Duration pilot_timeout = std::chrono::milliseconds(500);  // neutral after this without input
    Duration disarm_timeout = std::chrono::seconds(3);        // and disarm after this
    double slew_per_s = 4.0;       // max effort change per second per thruster; 0 disables
    double centred_threshold = 0.05;
    PwmRange pwm;
    std::vector<ThrusterChannel> channels;  // frame order
};

// Reads the `control` and `thrusters` parts of propulsion.yaml; channels must name each frame
// thruster exactly once.
ControllerParams load_controller_params(const ConfigSection& root, const Frame& frame);

struct Outputs {
    bool armed = false;
    std::vector<double> efforts;        // after slew, frame order
    std::vector<std::uint16_t> pwm_us;  // what the ESCs get
    std::vector<bool> saturated;
    std::uint32_t command_seq = 0;      // seq of the pilot input these reflect
};

struct Status {
    bool armed = false;
    bool failsafe_active = false;
    FailsafeReason failsafe_reason = FailsafeReason::None;
    Source active_source = Source::None;
    double gain = 0;
    bool saturated = false;
    bool unachievable_requested = false;
    std::string last_refusal;
    std::uint32_t rejected_commands = 0;
    bool operator==(const Status&) const = default;
};

class PropulsionController {
public:
    PropulsionController(const Frame& frame, ControllerParams params);

    // False, and counted, when any value is NaN, infinite or out of range; never applied.
    bool on_pilot_input(const PilotInput& input, TimePoint now);
    // Empty when armed; otherwise the refusal, also kept in status().last_refusal.
    std::optional<std::string> arm(TimePoint now);
    void disarm();

    // Advances timeouts and slew to `now` and returns what the thrusters get.
    Outputs update(TimePoint now);

    const Status& status() const { return status_; }
    const ThrusterAllocator& allocator() const { return allocator_; }
    const ControllerParams& params() const { return params_; }

private:
    bool pilot_centred() const;

    ThrusterAllocator allocator_;
    ControllerParams params_;
    Status status_;
    std::optional<PilotInput> last_input_;
    TimePoint last_input_time_{0};
    std::optional<TimePoint> last_update_;
    Eigen::VectorXd efforts_;
};

}  // namespace tritonz::propulsion
