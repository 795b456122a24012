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
#include "tritonz/propulsion/hold_control.hpp"
#include "tritonz/propulsion/pwm_mapping.hpp"
#include "tritonz/propulsion/safety_monitor.hpp"
#include "tritonz/propulsion/thruster_allocator.hpp"

namespace tritonz::propulsion {

// These mirror the IDL enums value for value (PilotSource, FailsafeReason, VehicleMode); the node
// checks that at compile time, so the logic needs no DDS types.
enum class Source { None, Topside, Web, Handheld, Autopilot, Test };
enum class FailsafeReason { None, PilotLoss, Leak, LowBattery, OverTemperature, OutputFault, DuplicateService,
                            CriticalBattery, SensingLost, ControlStall, PropulsionRestart };
enum class Mode { Manual, DepthHold, HeadingHold, Stabilize };
// Stabilize holds both.
inline bool holds_depth(Mode m) { return m == Mode::DepthHold || m == Mode::Stabilize; }
inline bool holds_heading(Mode m) { return m == Mode::HeadingHold || m == Mode::Stabilize; }

// What last made propulsion act for safety; kept until the next successful arm.
struct SafetyEvent {
    TimePoint when{0};
    FailsafeReason reason = FailsafeReason::None;
    bool disarmed = false;
    std::string detail;
    bool operator==(const SafetyEvent&) const = default;
};

struct PilotInput {
    double surge = 0, sway = 0, heave = 0, yaw = 0;
    double gain = 1.0;
    Source source = Source::None;
    std::uint32_t seq = 0;
    bool source_known = true;  // false: the sample named no source we know; rejected
};

// sensing/depth and sensing/attitude as the holds take them.
struct DepthSample {
    double depth_m = 0;
    bool valid = false;
};
struct HeadingSample {
    double heading_rad = 0;
    double yaw_rate_radps = 0;
    bool valid = false;
};

struct HoldParams {
    DepthHoldParams depth;
    HeadingHoldParams heading;
    Duration sensor_timeout = std::chrono::milliseconds(500);  // a reading older than this is lost
    // With the pilot's input lost, keep holding depth until the disarm instead of neutral.
    bool hold_depth_on_pilot_loss = false;
};

struct ControllerParams {
    Duration pilot_timeout = std::chrono::milliseconds(500);  // neutral after this without input
    Duration disarm_timeout = std::chrono::seconds(3);        // and disarm after this
    double slew_per_s = 4.0;       // max effort change per second per thruster; 0 disables
    double centred_threshold = 0.05;
    PwmRange pwm;
    std::vector<ThrusterChannel> channels;  // frame order
    HoldParams hold;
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
    Mode mode = Mode::Manual;
    bool failsafe_active = false;
    FailsafeReason failsafe_reason = FailsafeReason::None;
    Source active_source = Source::None;  // what the live input's samples claim
    bool pilot_live = false;              // an input within the pilot timeout: someone drives
    double gain = 0;  // as applied: the pilot's, capped while a safety action limits it
    bool saturated = false;
    bool unachievable_requested = false;
    std::string last_refusal;      // of the last arm or mode request, "" when it was granted
    std::uint32_t rejected_commands = 0;
    std::optional<SafetyEvent> last_event;
    // While a hold runs: its target and error (target - measured); the heave effort it learnt.
    std::optional<double> depth_target_m, depth_error_m;
    std::optional<double> heading_target_rad, heading_error_rad;
    double heave_feed_forward = 0;
    bool holding_depth_on_pilot_loss = false;
    bool operator==(const Status&) const = default;
};

// Who sends an arm or mode request, against who drives. Only the pilot in control may arm or
// change the mode (ArduSub's rule): another source takes over by flying (a stronger writer wins
// ownership on its first live command), then asks. Disarming is everyone's.
struct Requester {
    bool in_control = true;  // the request comes from the program, or the surface, that drives
    std::string in_control_is;  // who drives, for the refusal: "TOPSIDE 'tritonz-teleop' (strength 40)"
};

// A mode request's targets for its holds; unset: the depth (heading) of the moment.
struct HoldTargets {
    std::optional<double> depth_m;
    std::optional<double> heading_rad;
};

class PropulsionController {
public:
    PropulsionController(const Frame& frame, ControllerParams params);

    // False, and counted, when any value is NaN, infinite or out of range; never applied.
    bool on_pilot_input(const PilotInput& input, TimePoint now);
    // Empty when armed; otherwise the refusal, also kept in status().last_refusal.
    std::optional<std::string> arm(TimePoint now, const Requester& requester = {});
    void disarm();
    // Empty when the mode is now `mode`; otherwise why not (kept in status().last_refusal).
    // Targets are taken while armed only (arming holds where the vehicle is), for held axes,
    // within the depth limits.
    std::optional<std::string> request_mode(Mode mode, TimePoint now, const Requester& requester = {},
                                            const HoldTargets& targets = {});
    // The latest depth and heading readings (any rate); a hold mode needs one fresher than
    // params().hold.sensor_timeout and valid, and drops to MANUAL the moment it has none.
    void on_depth(const DepthSample& s, TimePoint now);
    void on_heading(const HeadingSample& s, TimePoint now);
    // Something outside the pilot loop makes flying unsafe: disarm now and record why.
    void safety_disarm(FailsafeReason reason, std::string detail, TimePoint now);
    // From now on every arm request is refused with `reason` (e.g. this process is stopping).
    void block_arming(std::string reason) { arming_blocked_ = std::move(reason); }
    // This process replaced one that was lost while armed (RunRecord): the last event says so
    // until the next arm, as if this process had seen it happen.
    void note_predecessor_lost(std::string detail, TimePoint now) {
        record_event(now, FailsafeReason::PropulsionRestart, true, std::move(detail));
    }
    // The thruster output failed: disarm, and refuse to arm from now on (the hardware is gone).
    void on_output_fault(const std::string& what, TimePoint now);

    // What sensing's conditions demand now (SafetyMonitor::update). A new or stronger demand is
    // recorded as the last event; Disarm disarms and refuses arming while it lasts; Surface
    // drives up on the vertical thrusters while armed, until the pilot overrides it (centre the
    // sticks, then fly); LimitGain caps the gain. When a demand clears, the pilot's command
    // drives again only after it has been centred once.
    void set_safety(const SafetyDemand& demand, double limit_gain, double surface_heave, TimePoint now);

    // Advances timeouts and slew to `now` and returns what the thrusters get. A call later than
    // the pilot timeout after the last one means this loop itself stood still (the process was
    // frozen or starved): it disarms, so the commands that queued up meanwhile, delivered all at
    // once on the thaw with fresh arrival times, are never flown.
    Outputs update(TimePoint now);

    const Status& status() const { return status_; }
    const ThrusterAllocator& allocator() const { return allocator_; }
    const ControllerParams& params() const { return params_; }

private:
    bool pilot_centred() const;
    // Empty when the reading is fresh and valid; otherwise why not, naming `what`.
    std::optional<std::string> depth_missing(TimePoint now) const;
    std::optional<std::string> heading_missing(TimePoint now) const;
    // Engages the holds of the mode; with `was`, only the axes `was` did not hold.
    void engage_holds(TimePoint now, std::optional<Mode> was = std::nullopt);
    void note_holds();  // the holds' targets and errors into status_
    // Drops a hold mode whose sensor is gone: MANUAL, with a safety event.
    void check_hold_sensors(TimePoint now);
    bool input_live(TimePoint now) const;  // a pilot input within the pilot timeout
    // Set when someone else drives now; a request needs live input first, so none is in control.
    std::optional<std::string> not_in_control(const Requester& requester, TimePoint now, const char* what) const;
    void record_event(TimePoint when, FailsafeReason reason, bool disarmed, std::string detail);

    ThrusterAllocator allocator_;
    ControllerParams params_;
    Status status_;
    std::optional<PilotInput> last_input_;
    TimePoint last_input_time_{0};
    std::optional<TimePoint> last_update_;
    Eigen::VectorXd efforts_;
    std::optional<std::string> output_fault_;
    std::optional<std::string> arming_blocked_;
    SafetyDemand safety_;
    double limit_gain_ = 1.0;
    bool limiting_gain() const;
    double applied_gain(double requested) const;
    double surface_heave_ = 0.0;
    bool surface_overridden_ = false;
    bool centred_since_surface_ = false;
    bool needs_centre_ = false;
    bool pilot_lost_ = false;  // armed and the pilot's input timed out  // a safety demand cleared: wait for centred sticks
    std::optional<std::pair<DepthSample, TimePoint>> depth_;
    std::optional<std::pair<HeadingSample, TimePoint>> heading_;
    DepthHold depth_hold_;
    HeadingHold heading_hold_;
    bool holds_ran_ = false;  // the mode's holds drove the last step
};

}  // namespace tritonz::propulsion
