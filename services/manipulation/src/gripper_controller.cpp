#include "tritonz/manipulation/gripper_controller.hpp"

#include <algorithm>
#include <cmath>

namespace tritonz::manipulation {

GripperParams load_gripper_params(const ConfigSection& root) {
    GripperParams p;
    const auto servo = root.section("servo");
    p.closed_us = static_cast<std::uint16_t>(servo.integer("closed_us", p.closed_us, 500, 2500));
    p.open_us = static_cast<std::uint16_t>(servo.integer("open_us", p.open_us, 500, 2500));
    if (p.closed_us == p.open_us) {
        servo.fail("open_us", "must differ from closed_us");
    }
    p.force_limit_us = static_cast<std::uint16_t>(servo.integer("force_limit_us", p.force_limit_us, 0, 500));
    const auto control = root.section("control");
    p.max_speed = control.number("max_speed_per_s", p.max_speed, 0.05, 10.0);
    p.command_timeout = from_seconds(control.number("command_timeout_s", 0.5, 0.1, 3.0));
    p.stall_time = from_seconds(control.number("stall_time_s", 0.3, 0.05, 5.0));
    p.end_tolerance = control.number("end_tolerance", p.end_tolerance, 0.0, 0.2);
    p.start_position = control.number("start_position", p.start_position, 0.0, 1.0);
    return p;
}

GripperController::GripperController(GripperParams params, std::optional<std::uint16_t> resume_pulse_us)
    : params_(params) {
    const double start = resume_pulse_us ? params_.position_for(*resume_pulse_us) : params_.start_position;
    status_.commanded = status_.target = status_.position = start;
    status_.pulse_us = params_.pulse_for(start);
    status_.at_end_stop = params_.at_end_stop(start);
}

std::uint16_t GripperParams::pulse_for(double position) const {
    const double p = std::clamp(position, 0.0, 1.0);
    return static_cast<std::uint16_t>(std::lround(closed_us + p * (open_us - closed_us)));
}

double GripperParams::position_for(std::uint16_t pulse_us) const {
    return std::clamp((pulse_us - static_cast<double>(closed_us)) / (open_us - static_cast<double>(closed_us)), 0.0, 1.0);
}

bool GripperController::on_command(const GripperCommandIn& c, TimePoint now) {
    const auto unit = [](double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; };
    const bool known = c.action == Action::Stop || c.action == Action::Open || c.action == Action::Close ||
                       c.action == Action::Position;
    if (!known || !unit(c.speed) || (c.action == Action::Position && !unit(c.position))) {
        ++status_.rejected_commands;
        return false;
    }
    update(now);
    switch (c.action) {
        case Action::Stop: status_.target = status_.commanded; break;
        case Action::Open: status_.target = 1.0; break;
        case Action::Close: status_.target = 0.0; break;
        case Action::Position: status_.target = c.position; break;
    }
    speed_ = (c.speed > 0 ? c.speed : 1.0) * params_.max_speed;
    status_.source = c.source;
    last_command_ = now;
    command_live_ = true;
    return true;
}

void GripperController::on_feedback(double position, TimePoint now) {
    if (std::isfinite(position)) {
        measured_ = std::clamp(position, 0.0, 1.0);
        status_.feedback = true;
    }
    update(now);
}

const GripperStatus& GripperController::update(TimePoint now) {
    const double dt = last_update_ ? std::max(0.0, to_seconds(now - *last_update_)) : 0.0;
    last_update_ = now;
    if (command_live_ && now - last_command_ > params_.command_timeout) {
        // Commands stopped: stay exactly where the servo is being held, squeeze included.
        command_live_ = false;
        status_.target = status_.commanded;
        status_.source = 0;
    }
    double next = status_.commanded;
    if (command_live_) {
        const double step = speed_ * dt;
        next += std::clamp(status_.target - next, -step, step);
    }
    // The force limit: never sent further closed than force_limit_us past where the jaws are
    // (and never opened to get there: that would loosen a grip already held).
    bool pressing = false;
    if (measured_) {
        const double limit = static_cast<double>(params_.force_limit_us) / std::abs(params_.open_us - static_cast<double>(params_.closed_us));
        const double floor = *measured_ - limit;
        if (next < floor) {
            next = std::min(status_.commanded, floor);
        }
        pressing = next <= floor + 1e-6 && *measured_ > params_.end_tolerance;
    }
    // Stalled: pressing while the jaws stay put, for stall_time.
    if (!pressing || (press_start_ && std::abs(*measured_ - press_start_->second) > 2 * params_.end_tolerance)) {
        press_start_.reset();
    }
    if (pressing && !press_start_) {
        press_start_ = std::pair{now, *measured_};
    }
    status_.moving = std::abs(next - status_.commanded) > 1e-9;
    status_.commanded = std::clamp(next, 0.0, 1.0);
    status_.pulse_us = params_.pulse_for(status_.commanded);
    status_.position = measured_ ? *measured_ : status_.commanded;
    status_.stalled = press_start_ && now - press_start_->first >= params_.stall_time;
    status_.at_end_stop = params_.at_end_stop(status_.position);
    return status_;
}

}  // namespace tritonz::manipulation
