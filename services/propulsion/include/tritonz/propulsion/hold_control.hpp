#pragma once
// Closed-loop depth and heading hold, free of DDS: a PID with anti-windup and derivative on
// measurement, and the two holds built on it the way ArduSub's ALT_HOLD and STABILIZE behave for
// a pilot: off-centre, the heave (yaw) stick moves the target; centred, the depth (heading)
// reached is held. Depth is positive down and heading clockwise, as the heave and yaw efforts
// are, so a positive error asks for a positive effort. Time is the caller's (fake in tests).

#include <optional>

#include "tritonz/common/clock.hpp"

namespace tritonz::propulsion {

// `angle` in (-pi, pi].
double wrap_pi(double angle);

struct PidGains {
    double kp = 0, ki = 0, kd = 0;
    double output_limit = 1.0;    // |output| never exceeds it (the effort range)
    double integral_limit = 0.5;  // |ki * integral| never exceeds it
};

class Pid {
public:
    explicit Pid(PidGains gains) : gains_(gains) {}
    // `error` = target - measured; `measured_rate` the measurement's derivative, from the
    // sensor where it has one (a gyro) or estimated: the derivative term acts on it, so a step
    // of the target gives no kick. The integral only grows while the output is not held at its
    // limit by an error of the same sign (conditional integration), so it does not wind up.
    // `feed_forward` is added before the limit.
    double update(double error, double measured_rate, Duration dt, double feed_forward = 0);
    void reset() { integral_ = 0; }
    double integral_term() const { return gains_.ki * integral_; }
    // Takes `amount` out of the integral term (to move it into a feed-forward).
    void drain(double amount);
    const PidGains& gains() const { return gains_; }

private:
    PidGains gains_;
    double integral_ = 0;
};

// A measurement's rate from its samples: finite differences through a first-order low-pass.
class RateEstimate {
public:
    explicit RateEstimate(Duration time_constant) : tau_(to_seconds(time_constant)) {}
    double update(double value, TimePoint at);
    void reset() { last_.reset(); rate_ = 0; }
    double rate() const { return rate_; }

private:
    double tau_;
    std::optional<std::pair<double, TimePoint>> last_;
    double rate_ = 0;
};

struct DepthHoldParams {
    PidGains pid{20.0, 3.0, 16.0, 1.0, 0.5};  // as deploy/config/propulsion.yaml
    double stick_rate_mps = 0.5;      // the target's speed at full heave stick
    double stick_deadband = 0.05;     // |stick| below this is centred
    double surface_margin_m = 0.1;    // the target never above this depth
    double max_depth_m = 10.0;        // nor below this
    // The heave effort the vehicle needs to stay put (net buoyancy) is learnt while holding:
    // the integral term drains into it with this time constant, and it is kept when the hold
    // ends, so the next hold starts near it instead of sinking or rising first.
    Duration feed_forward_learning = std::chrono::seconds(20);
};

class DepthHold {
public:
    explicit DepthHold(DepthHoldParams params) : params_(params), pid_(params.pid), rate_(std::chrono::milliseconds(150)) {}
    // Starts holding the depth measured now (the feed-forward learnt so far is kept).
    void engage(double depth_m, TimePoint now);
    // The heave effort for this control step: the latest depth, measured at `depth_at` (its
    // rate comes from the readings' own times, so a reading held over several steps gives no
    // spike), and the pilot's heave stick [-1, 1].
    double update(double depth_m, TimePoint depth_at, double stick, TimePoint now);
    // Moves the target (a step: the derivative acts on the measurement, so no kick). False, and
    // unchanged, when `target_m` is not finite or outside [surface margin, max depth].
    bool set_target(double target_m, double depth_m);
    double target_m() const { return target_; }
    double error_m() const { return error_; }
    double feed_forward() const { return feed_forward_; }

private:
    double clamp_target(double t) const;
    DepthHoldParams params_;
    Pid pid_;
    RateEstimate rate_;
    double target_ = 0;
    double error_ = 0;
    double feed_forward_ = 0;
    bool stick_was_off_ = false;
    std::optional<TimePoint> last_;
};

struct HeadingHoldParams {
    PidGains pid{14.0, 0.3, 12.0, 1.0, 0.3};
    double stick_rate_radps = 1.0;  // the target's turn rate at full yaw stick
    double stick_deadband = 0.05;
};

class HeadingHold {
public:
    explicit HeadingHold(HeadingHoldParams params) : params_(params), pid_(params.pid) {}
    void engage(double heading_rad, TimePoint now);
    // The yaw effort: heading in radians (clockwise), its rate from the gyro, the pilot's yaw stick.
    double update(double heading_rad, double yaw_rate_radps, double stick, TimePoint now);
    // False, and unchanged, when `target_rad` is not finite.
    bool set_target(double target_rad, double heading_rad);
    double target_rad() const { return target_; }
    double error_rad() const { return error_; }

private:
    HeadingHoldParams params_;
    Pid pid_;
    double target_ = 0;
    double error_ = 0;
    bool stick_was_off_ = false;
    std::optional<TimePoint> last_;
};

}  // namespace tritonz::propulsion
