#include "tritonz/propulsion/hold_control.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tritonz::propulsion {

namespace {
// A hold not updated for a while (the pilot's input was lost, the loop stalled) resumes as if one
// step had passed: a stick held meanwhile must not move the target by seconds' worth at once.
constexpr Duration kLongestStep = std::chrono::milliseconds(100);
Duration step_since(const std::optional<TimePoint>& last, TimePoint now) {
    return last && now > *last ? std::min(now - *last, kLongestStep) : Duration{0};
}
}  // namespace

double wrap_pi(double angle) {
    const double two_pi = 2 * std::numbers::pi;
    double a = std::fmod(angle + std::numbers::pi, two_pi);
    if (a <= 0) {
        a += two_pi;
    }
    return a - std::numbers::pi;
}

double Pid::update(double error, double measured_rate, Duration dt, double feed_forward) {
    const double limit = gains_.output_limit;
    const double dt_s = to_seconds(dt);
    if (!std::isfinite(error) || !std::isfinite(measured_rate) || !std::isfinite(feed_forward) || dt_s < 0) {
        // Whoever holds must drop the mode on a bad reading; until then the state is not poisoned.
        return std::clamp(std::isfinite(feed_forward) ? feed_forward : 0.0, -limit, limit);
    }
    const double proportional = gains_.kp * error;
    const double derivative = -gains_.kd * measured_rate;
    const double unlimited = feed_forward + proportional + gains_.ki * integral_ + derivative;
    const bool pushing_into_limit = std::abs(unlimited) >= limit && (unlimited > 0) == (error > 0);
    if (gains_.ki > 0 && !pushing_into_limit) {
        const double bound = gains_.integral_limit / gains_.ki;
        integral_ = std::clamp(integral_ + error * dt_s, -bound, bound);
    }
    return std::clamp(feed_forward + proportional + gains_.ki * integral_ + derivative, -limit, limit);
}

void Pid::drain(double amount) {
    if (gains_.ki > 0) {
        integral_ -= amount / gains_.ki;
    }
}

double RateEstimate::update(double value, TimePoint at) {
    if (last_ && at > last_->second) {
        const double dt = to_seconds(at - last_->second);
        const double raw = (value - last_->first) / dt;
        rate_ += dt / (tau_ + dt) * (raw - rate_);
    }
    last_ = {value, at};
    return rate_;
}

double DepthHold::clamp_target(double t) const {
    return std::clamp(t, params_.surface_margin_m, std::max(params_.surface_margin_m, params_.max_depth_m));
}

void DepthHold::engage(double depth_m, TimePoint now) {
    target_ = clamp_target(depth_m);
    error_ = target_ - depth_m;
    pid_.reset();
    rate_.reset();
    rate_.update(depth_m, now);
    stick_was_off_ = false;
    last_ = now;
}

bool DepthHold::set_target(double target_m, double depth_m) {
    if (!std::isfinite(target_m) || clamp_target(target_m) != target_m) {
        return false;
    }
    target_ = target_m;
    error_ = target_ - depth_m;
    stick_was_off_ = false;
    return true;
}

double DepthHold::update(double depth_m, TimePoint depth_at, double stick, TimePoint now) {
    const Duration dt = step_since(last_, now);
    last_ = now;
    const double rate = rate_.update(depth_m, depth_at);
    const bool off = std::abs(stick) > params_.stick_deadband;
    if (off) {
        target_ = clamp_target(target_ + stick * params_.stick_rate_mps * to_seconds(dt));
    } else if (stick_was_off_) {
        target_ = clamp_target(depth_m);  // released: hold the depth reached
    }
    stick_was_off_ = off;
    error_ = target_ - depth_m;
    const double out = pid_.update(error_, rate, dt, feed_forward_);
    // Net buoyancy is what the integral settles at: move it over slowly, output unchanged.
    const double tau = to_seconds(params_.feed_forward_learning);
    if (tau > 0) {
        const double moved = pid_.integral_term() * std::min(1.0, to_seconds(dt) / tau);
        pid_.drain(moved);
        feed_forward_ = std::clamp(feed_forward_ + moved, -params_.pid.output_limit, params_.pid.output_limit);
    }
    return out;
}

void HeadingHold::engage(double heading_rad, TimePoint now) {
    target_ = wrap_pi(heading_rad);
    error_ = 0;
    pid_.reset();
    stick_was_off_ = false;
    last_ = now;
}

bool HeadingHold::set_target(double target_rad, double heading_rad) {
    if (!std::isfinite(target_rad)) {
        return false;
    }
    target_ = wrap_pi(target_rad);
    error_ = wrap_pi(target_ - heading_rad);
    stick_was_off_ = false;
    return true;
}

double HeadingHold::update(double heading_rad, double yaw_rate_radps, double stick, TimePoint now) {
    const Duration dt = step_since(last_, now);
    last_ = now;
    const bool off = std::abs(stick) > params_.stick_deadband;
    if (off) {
        target_ = wrap_pi(target_ + stick * params_.stick_rate_radps * to_seconds(dt));
    } else if (stick_was_off_) {
        target_ = wrap_pi(heading_rad);
    }
    stick_was_off_ = off;
    error_ = wrap_pi(target_ - heading_rad);  // the short way round
    return pid_.update(error_, yaw_rate_radps, dt);
}

}  // namespace tritonz::propulsion
