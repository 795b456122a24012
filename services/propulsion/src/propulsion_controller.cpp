#include "tritonz/propulsion/propulsion_controller.hpp"

#include <cmath>
#include <numbers>
#include <set>

#include <fmt/format.h>

namespace tritonz::propulsion {

ControllerParams load_controller_params(const ConfigSection& root, const Frame& frame) {
    ControllerParams p;
    const auto control = root.section("control");
    p.pilot_timeout = from_seconds(control.number("pilot_timeout_s", 0.5, 0.1, 3.0));
    p.disarm_timeout = from_seconds(control.number("disarm_timeout_s", 3.0, 0.2, 600.0));
    if (p.disarm_timeout <= p.pilot_timeout) {
        control.fail("disarm_timeout_s", "must be longer than pilot_timeout_s");
    }
    p.slew_per_s = control.number("slew_per_s", p.slew_per_s, 0.0, 1000.0);
    p.centred_threshold = control.number("centred_threshold", p.centred_threshold, 0.0, 0.5);

    const auto hold = root.section("hold");
    p.hold.sensor_timeout = from_seconds(hold.number("sensor_timeout_s", to_seconds(p.hold.sensor_timeout), 0.05, 5.0));
    p.hold.hold_depth_on_pilot_loss = hold.boolean("hold_depth_on_pilot_loss", p.hold.hold_depth_on_pilot_loss);
    const auto gains = [](const ConfigSection& s, PidGains g) {
        g.kp = s.number("kp", g.kp, 0.0, 100.0);
        g.ki = s.number("ki", g.ki, 0.0, 100.0);
        g.kd = s.number("kd", g.kd, 0.0, 100.0);
        g.integral_limit = s.number("integral_limit", g.integral_limit, 0.0, 1.0);
        return g;
    };
    const auto depth = hold.section("depth");
    auto& d = p.hold.depth;
    d.pid = gains(depth, d.pid);
    d.stick_rate_mps = depth.number("stick_rate_mps", d.stick_rate_mps, 0.01, 5.0);
    d.surface_margin_m = depth.number("surface_margin_m", d.surface_margin_m, 0.0, 10.0);
    d.max_depth_m = depth.number("max_depth_m", d.max_depth_m, 0.1, 300.0);
    if (d.max_depth_m <= d.surface_margin_m) {
        depth.fail("max_depth_m", "must be deeper than surface_margin_m");
    }
    d.feed_forward_learning = from_seconds(depth.number("feed_forward_learning_s", to_seconds(d.feed_forward_learning), 0.0, 600.0));
    const auto heading = hold.section("heading");
    auto& h = p.hold.heading;
    h.pid = gains(heading, h.pid);
    h.stick_rate_radps = heading.number("stick_rate_dps", h.stick_rate_radps * 180 / std::numbers::pi, 1.0, 360.0) *
                         std::numbers::pi / 180;

    const auto pwm = root.section("pwm");
    p.pwm.min_us = static_cast<std::uint16_t>(pwm.integer("min_us", 1100, 500, 2500));
    p.pwm.neutral_us = static_cast<std::uint16_t>(pwm.integer("neutral_us", 1500, 500, 2500));
    p.pwm.max_us = static_cast<std::uint16_t>(pwm.integer("max_us", 1900, 500, 2500));
    p.pwm.dead_band = pwm.number("dead_band", p.pwm.dead_band, 0.0, 0.5);
    if (!(p.pwm.min_us < p.pwm.neutral_us && p.pwm.neutral_us < p.pwm.max_us)) {
        pwm.fail("neutral_us", "must lie strictly between min_us and max_us");
    }

    p.channels.resize(frame.thrusters.size());
    std::vector<bool> seen(frame.thrusters.size(), false);
    std::set<long> channels_used;
    for (const auto& item : root.list("thrusters")) {
        const std::string name = item.text("name", "");
        const int i = frame.index_of(name);
        if (i < 0) {
            item.fail("name", "'" + name + "' is not a thruster of frame '" + frame.name + "'");
        }
        if (seen[static_cast<std::size_t>(i)]) {
            item.fail("name", "'" + name + "' is listed twice");
        }
        const long channel = item.integer("channel", 0, 0, 15);
        if (!channels_used.insert(channel).second) {
            item.fail("channel", "channel " + std::to_string(channel) + " is used twice");
        }
        seen[static_cast<std::size_t>(i)] = true;
        p.channels[static_cast<std::size_t>(i)] = {name, static_cast<int>(channel), item.boolean("reverse", false)};
    }
    for (std::size_t i = 0; i < seen.size(); ++i) {
        if (!seen[i]) {
            root.fail("thrusters", "frame thruster '" + frame.thrusters[i].name + "' has no channel");
        }
    }
    return p;
}

PropulsionController::PropulsionController(const Frame& frame, ControllerParams params)
    : allocator_(frame),
      params_(std::move(params)),
      efforts_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(frame.thrusters.size()))),
      depth_hold_(params_.hold.depth),
      heading_hold_(params_.hold.heading) {}

void PropulsionController::on_depth(const DepthSample& s, TimePoint now) {
    depth_ = {s, now};
    if (!std::isfinite(s.depth_m)) {
        depth_->first.valid = false;
    }
}

void PropulsionController::on_heading(const HeadingSample& s, TimePoint now) {
    heading_ = {s, now};
    if (!std::isfinite(s.heading_rad) || !std::isfinite(s.yaw_rate_radps)) {
        heading_->first.valid = false;
    }
}

namespace {
template <class Sample>
std::optional<std::string> missing(const std::optional<std::pair<Sample, TimePoint>>& r, TimePoint now, Duration timeout,
                                   const char* topic) {
    // Short: these end up in a refusal (96 characters) and a safety event's detail (64).
    if (!r) {
        return fmt::format("no {} yet", topic);
    }
    if (!r->first.valid) {
        return fmt::format("{} invalid", topic);
    }
    if (now - r->second > timeout) {
        return fmt::format("{} {:.1f} s old", topic, to_seconds(now - r->second));
    }
    return std::nullopt;
}
}  // namespace

std::optional<std::string> PropulsionController::depth_missing(TimePoint now) const {
    return missing(depth_, now, params_.hold.sensor_timeout, "sensing/depth");
}

std::optional<std::string> PropulsionController::heading_missing(TimePoint now) const {
    return missing(heading_, now, params_.hold.sensor_timeout, "sensing/attitude");
}

void PropulsionController::engage_holds(TimePoint now, std::optional<Mode> was) {
    // An axis already held keeps its target and integral: moving from DEPTH_HOLD to STABILIZE
    // must not step the heave.
    if (holds_depth(status_.mode) && depth_ && !(was && holds_depth(*was))) {
        depth_hold_.engage(depth_->first.depth_m, now);
    }
    if (holds_heading(status_.mode) && heading_ && !(was && holds_heading(*was))) {
        heading_hold_.engage(heading_->first.heading_rad, now);
    }
}

void PropulsionController::note_holds() {
    // A target is a setting; an error is a measurement, shown only from a hold that ran this step.
    const bool depth = holds_depth(status_.mode);
    status_.depth_target_m = depth ? std::optional(depth_hold_.target_m()) : std::nullopt;
    status_.depth_error_m = depth && holds_ran_ ? std::optional(depth_hold_.error_m()) : std::nullopt;
    status_.heave_feed_forward = depth_hold_.feed_forward();
    const bool heading = holds_heading(status_.mode);
    status_.heading_target_rad = heading ? std::optional(heading_hold_.target_rad()) : std::nullopt;
    status_.heading_error_rad = heading && holds_ran_ ? std::optional(heading_hold_.error_rad()) : std::nullopt;
}

void PropulsionController::check_hold_sensors(TimePoint now) {
    std::optional<std::string> lost;
    if (holds_depth(status_.mode)) {
        lost = depth_missing(now);
    }
    if (!lost && holds_heading(status_.mode)) {
        lost = heading_missing(now);
    }
    if (!lost) {
        return;
    }
    const auto was = status_.mode;
    status_.mode = Mode::Manual;
    note_holds();
    if (!status_.armed) {
        return;  // nothing was held; the last event (why it disarmed, perhaps) stays what it is
    }
    const char* name = was == Mode::DepthHold ? "DEPTH_HOLD" : was == Mode::HeadingHold ? "HEADING_HOLD" : "STABILIZE";
    record_event(now, FailsafeReason::SensingLost, false, fmt::format("{}: {} to MANUAL", *lost, name));
}

bool PropulsionController::on_pilot_input(const PilotInput& in, TimePoint now) {
    const auto in_unit = [](double v) { return std::isfinite(v) && v >= -1.0 && v <= 1.0; };
    const bool valid = in_unit(in.surge) && in_unit(in.sway) && in_unit(in.heave) && in_unit(in.yaw) &&
                       std::isfinite(in.gain) && in.gain >= 0.0 && in.gain <= 1.0 && in.source_known;
    if (!valid) {
        ++status_.rejected_commands;
        return false;
    }
    last_input_ = in;
    last_input_time_ = now;
    status_.active_source = in.source;
    status_.pilot_live = true;
    status_.gain = applied_gain(in.gain);
    return true;
}

bool PropulsionController::limiting_gain() const {
    return safety_.action == SafetyAction::LimitGain || (safety_.action == SafetyAction::Surface && surface_overridden_);
}

double PropulsionController::applied_gain(double requested) const {
    return limiting_gain() ? std::min(requested, limit_gain_) : requested;
}

bool PropulsionController::pilot_centred() const {
    if (!last_input_) {
        return false;
    }
    const double t = params_.centred_threshold;
    const auto& c = *last_input_;
    return std::abs(c.surge * c.gain) <= t && std::abs(c.sway * c.gain) <= t && std::abs(c.heave * c.gain) <= t &&
           std::abs(c.yaw * c.gain) <= t;
}

bool PropulsionController::input_live(TimePoint now) const {
    return last_input_ && now - last_input_time_ <= params_.pilot_timeout;
}

std::optional<std::string> PropulsionController::not_in_control(const Requester& requester, TimePoint now,
                                                                const char* what) const {
    if (!input_live(now) || requester.in_control) {
        return std::nullopt;
    }
    // Worded for the handheld's LCD too: its two lines read "another pilot is" / "in control:".
    return "another pilot is in control: " + requester.in_control_is + "; " + what + " from it";
}

std::optional<std::string> PropulsionController::arm(TimePoint now, const Requester& requester) {
    update(now);  // bring timeouts up to date first
    std::optional<std::string> refusal;
    if (output_fault_) {
        refusal = "thruster output failed: " + *output_fault_;
    } else if (arming_blocked_) {
        refusal = *arming_blocked_;
    } else if (!input_live(now)) {
        refusal = "no live pilot input: start a pilot source (tritonz teleop) first";
    } else if (auto other = not_in_control(requester, now, "arm")) {
        refusal = std::move(other);
    } else if (safety_.action == SafetyAction::Disarm) {
        refusal = safety_.detail;
    } else if (status_.failsafe_active && status_.failsafe_reason == FailsafeReason::PilotLoss) {
        refusal = "failsafe active: pilot input was lost";
    } else if (!pilot_centred()) {
        refusal = "pilot input is not centred";
    }
    if (refusal) {
        status_.last_refusal = *refusal;
        return refusal;
    }
    status_.armed = true;
    engage_holds(now);  // a hold mode holds where the vehicle is when armed
    holds_ran_ = true;
    status_.last_refusal.clear();
    status_.last_event.reset();  // the pilot has seen it and armed again
    efforts_.setZero();
    return std::nullopt;
}

void PropulsionController::disarm() {
    status_.armed = false;
    efforts_.setZero();
}

std::optional<std::string> PropulsionController::request_mode(Mode mode, TimePoint now, const Requester& requester,
                                                              const HoldTargets& targets) {
    std::optional<std::string> refusal;
    const auto& d = params_.hold.depth;
    if (auto other = not_in_control(requester, now, "change the mode")) {
        refusal = std::move(other);
    } else if (mode != Mode::Manual && mode != Mode::DepthHold && mode != Mode::HeadingHold && mode != Mode::Stabilize) {
        refusal = "unknown mode " + std::to_string(static_cast<int>(mode));
    } else if (const auto why = holds_depth(mode) ? depth_missing(now) : std::nullopt) {
        refusal = "depth hold needs a fresh, valid depth: " + *why;
    } else if (const auto why_not = holds_heading(mode) ? heading_missing(now) : std::nullopt) {
        refusal = "heading hold needs a fresh, valid heading: " + *why_not;
    } else if ((targets.depth_m || targets.heading_rad) && !status_.armed) {
        refusal = "a hold's target is set while armed (arming holds where the vehicle is)";
    } else if (targets.depth_m && !holds_depth(mode)) {
        refusal = "a depth target needs depth-hold or stabilize";
    } else if (targets.heading_rad && !holds_heading(mode)) {
        refusal = "a heading target needs heading-hold or stabilize";
    } else if (targets.depth_m && !(*targets.depth_m >= d.surface_margin_m && *targets.depth_m <= d.max_depth_m)) {
        refusal = fmt::format("depth target {} m outside [{}, {}] m", *targets.depth_m, d.surface_margin_m, d.max_depth_m);
    } else if (targets.heading_rad && !std::isfinite(*targets.heading_rad)) {
        refusal = "heading target is not a number";
    }
    if (refusal) {
        status_.last_refusal = *refusal;
        return refusal;
    }
    const Mode was = status_.mode;
    status_.mode = mode;
    status_.last_refusal.clear();
    engage_holds(now, was);  // newly held axes at the depth and heading of this moment
    if (targets.depth_m) {
        depth_hold_.set_target(*targets.depth_m, depth_->first.depth_m);
    }
    if (targets.heading_rad) {
        heading_hold_.set_target(*targets.heading_rad, heading_->first.heading_rad);
    }
    if (status_.armed && (targets.depth_m || targets.heading_rad)) {
        holds_ran_ = true;  // engaged now: the next step must not engage again and drop the target
    }
    note_holds();
    return std::nullopt;
}

void PropulsionController::safety_disarm(FailsafeReason reason, std::string detail, TimePoint now) {
    const bool was_armed = status_.armed;
    disarm();
    record_event(now, reason, was_armed, std::move(detail));
}

namespace {
FailsafeReason reason_of(SafetyCondition c) {
    switch (c) {
        case SafetyCondition::Leak: return FailsafeReason::Leak;
        case SafetyCondition::LowBattery: return FailsafeReason::LowBattery;
        case SafetyCondition::CriticalBattery: return FailsafeReason::CriticalBattery;
        case SafetyCondition::OverTemperature: return FailsafeReason::OverTemperature;
        case SafetyCondition::SensingSilent: return FailsafeReason::SensingLost;
    }
    return FailsafeReason::None;
}
}  // namespace

void PropulsionController::set_safety(const SafetyDemand& d, double limit_gain, double surface_heave, TimePoint now) {
    limit_gain_ = limit_gain;
    surface_heave_ = surface_heave;
    if (d.action == safety_.action && d.condition == safety_.condition) {
        safety_.detail = d.detail;  // the same demand; its numbers move
        return;
    }
    const bool stronger = d.action > safety_.action || (d.action != SafetyAction::None && d.condition != safety_.condition);
    const bool overriding = safety_.action >= SafetyAction::LimitGain;
    if (d.action < SafetyAction::LimitGain && overriding) {
        needs_centre_ = true;  // nothing lurches when the vehicle hands control back
    }
    if (d.action == SafetyAction::Surface && safety_.action != SafetyAction::Surface) {
        surface_overridden_ = false;
        centred_since_surface_ = false;
    }
    safety_ = d;
    if (!stronger || d.action == SafetyAction::None) {
        return;
    }
    if (d.action == SafetyAction::Disarm) {
        safety_disarm(reason_of(d.condition), d.detail, now);
    } else {
        record_event(now, reason_of(d.condition), false, d.detail);
    }
}

void PropulsionController::on_output_fault(const std::string& what, TimePoint now) {
    output_fault_ = what;
    const bool was_armed = status_.armed;
    disarm();
    record_event(now, FailsafeReason::OutputFault, was_armed, "thruster output failed: " + what);
}

void PropulsionController::record_event(TimePoint when, FailsafeReason reason, bool disarmed, std::string detail) {
    status_.last_event = SafetyEvent{when, reason, disarmed, std::move(detail)};
}

Outputs PropulsionController::update(TimePoint now) {
    const double dt = last_update_ ? std::max(0.0, to_seconds(now - *last_update_)) : 0.0;
    if (status_.armed && last_update_ && now - *last_update_ > params_.pilot_timeout) {
        disarm();
        status_.last_refusal.clear();
        record_event(now, FailsafeReason::ControlStall, true,
                     fmt::format("control loop stood still for {:.1f} s (frozen or starved): disarmed", dt));
    }
    last_update_ = now;
    check_hold_sensors(now);

    const Duration silence = last_input_ ? now - last_input_time_ : Duration::max();
    const bool lost = silence > params_.pilot_timeout;
    const bool was_lost = pilot_lost_;
    pilot_lost_ = lost && status_.armed;
    if (status_.armed && lost && !was_lost) {
        record_event(last_input_time_ + params_.pilot_timeout, FailsafeReason::PilotLoss, false,
                     fmt::format("pilot input lost for {:.1f} s: {}", to_seconds(params_.pilot_timeout),
                                 params_.hold.hold_depth_on_pilot_loss && holds_depth(status_.mode)
                                     ? "holding depth, rest neutral"
                                     : "thrusters neutral"));
    }
    if (status_.armed && silence > params_.disarm_timeout) {
        // Stays disarmed when the link returns: re-arming needs a centred stick and a request.
        disarm();
        pilot_lost_ = true;
        status_.last_refusal.clear();
        record_event(last_input_time_ + params_.disarm_timeout, FailsafeReason::PilotLoss, true,
                     fmt::format("pilot input lost for {:.1f} s: disarmed", to_seconds(params_.disarm_timeout)));
    }
    if (lost) {
        status_.active_source = Source::None;
        status_.pilot_live = false;
    }
    const bool surfacing = status_.armed && safety_.action == SafetyAction::Surface && !surface_overridden_;
    const bool limiting = limiting_gain();
    status_.failsafe_active = pilot_lost_ || output_fault_.has_value() || surfacing || limiting;
    status_.failsafe_reason = output_fault_ ? FailsafeReason::OutputFault
                              : pilot_lost_ ? FailsafeReason::PilotLoss
                              : safety_.action != SafetyAction::None ? reason_of(safety_.condition)
                                                                     : FailsafeReason::None;

    // The pilot takes over from surfacing by centring the sticks, then flying; after any safety
    // demand ends, the pilot drives again only from centred sticks.
    const bool centred = pilot_centred();
    if (safety_.action == SafetyAction::Surface && !surface_overridden_ && !lost) {
        if (centred) {
            centred_since_surface_ = true;
        } else if (centred_since_surface_) {
            surface_overridden_ = true;
        }
    }
    if (needs_centre_ && centred) {
        needs_centre_ = false;
    }

    if (last_input_) {
        status_.gain = applied_gain(last_input_->gain);
    }
    Eigen::VectorXd target = Eigen::VectorXd::Zero(efforts_.size());
    bool ran_holds = false;
    status_.saturated = false;
    status_.unachievable_requested = false;
    if (surfacing) {
        target = allocator_.allocate(Eigen::Vector4d(0, 0, -surface_heave_, 0)).efforts;
    } else if (status_.armed && !pilot_lost_ && !output_fault_ && last_input_ && !needs_centre_) {
        const auto& c = *last_input_;
        const double g = applied_gain(c.gain);
        Eigen::Vector4d wrench(c.surge * g, c.sway * g, c.heave * g, c.yaw * g);
        // In a hold the heave (yaw) stick moves the hold's target; a safety gain cap still caps it.
        // A hold bypassed since its last step (surfacing, pilot loss, waiting for centred sticks)
        // starts again where the vehicle is, not at a target it had before.
        if (!holds_ran_) {
            engage_holds(now);
        }
        const double cap = applied_gain(1.0);
        if (holds_depth(status_.mode)) {
            wrench(2) = std::clamp(depth_hold_.update(depth_->first.depth_m, depth_->second, c.heave, now), -cap, cap);
        }
        if (holds_heading(status_.mode)) {
            wrench(3) = std::clamp(
                heading_hold_.update(heading_->first.heading_rad, heading_->first.yaw_rate_radps, c.yaw, now), -cap, cap);
        }
        ran_holds = true;
        const Allocation a = allocator_.allocate(wrench);
        target = a.efforts;
        status_.saturated = a.saturated;
        status_.unachievable_requested = a.unachievable_requested;
    }
    status_.holding_depth_on_pilot_loss = status_.armed && pilot_lost_ && !output_fault_ && !surfacing &&
                                          params_.hold.hold_depth_on_pilot_loss && holds_depth(status_.mode);
    if (status_.holding_depth_on_pilot_loss) {
        const double cap = applied_gain(1.0);
        const double heave = std::clamp(depth_hold_.update(depth_->first.depth_m, depth_->second, 0, now), -cap, cap);
        target = allocator_.allocate(Eigen::Vector4d(0, 0, heave, 0)).efforts;
        ran_holds = true;
    }
    holds_ran_ = ran_holds && (holds_depth(status_.mode) || holds_heading(status_.mode));
    note_holds();

    if (!status_.armed || output_fault_ || (pilot_lost_ && !surfacing && !status_.holding_depth_on_pilot_loss)) {
        efforts_.setZero();  // neutral at once: safety never waits for the slew limit
    } else if (params_.slew_per_s > 0) {
        const double step = params_.slew_per_s * dt;
        efforts_ += (target - efforts_).cwiseMax(-step).cwiseMin(step);
    } else {
        efforts_ = target;
    }

    Outputs out;
    out.armed = status_.armed;
    out.command_seq = last_input_ ? last_input_->seq : 0;
    for (Eigen::Index i = 0; i < efforts_.size(); ++i) {
        const double e = efforts_(i);
        out.efforts.push_back(e);
        out.pwm_us.push_back(status_.armed ? effort_to_pwm(e, params_.pwm, params_.channels[static_cast<std::size_t>(i)].reverse)
                                           : params_.pwm.neutral_us);
        out.saturated.push_back(status_.saturated && std::abs(std::abs(target(i)) - 1.0) < 1e-9);
    }
    return out;
}

}  // namespace tritonz::propulsion
