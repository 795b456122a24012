#include "propulsion_node.hpp"

#include <spdlog/spdlog.h>

namespace tritonz::propulsion {

namespace {
constexpr Duration kStatusPeriod = std::chrono::milliseconds(100);  // status at least at 10 Hz
}

PropulsionNode::PropulsionNode(Participant& participant, const Frame& frame, PropulsionController& controller,
                               PwmOutput& output, Clock& clock, double rate_hz)
    : frame_(frame),
      controller_(controller),
      output_(output),
      clock_(clock),
      period_(from_seconds(1.0 / rate_hz)),
      health_(participant, "propulsion"),
      outputs_writer_(participant.make_writer(topics::propulsion_thrusters)),
      status_writer_(participant.make_writer(topics::propulsion_status)) {
    outputs_msg_.thrusters().resize(frame.thrusters.size());
    for (std::size_t i = 0; i < frame.thrusters.size(); ++i) {
        outputs_msg_.thrusters()[i].name(frame.thrusters[i].name);
    }
    for (const auto dof : controller.allocator().unachievable()) {
        status_msg_.unachievable_dofs().push_back(static_cast<msg::Dof>(static_cast<int>(dof)));
    }
    status_msg_.backend(output.name());
    // Readers last: their callbacks use everything above.
    command_reader_ = participant.make_reader(topics::pilot_command,
                                              [this](const msg::PilotCommand& c) { on_command(c); });
    arm_reader_ = participant.make_reader(topics::propulsion_arm,
                                          [this](const msg::ArmRequest& r) { on_arm(r); });
}

void PropulsionNode::on_command(const msg::PilotCommand& cmd) {
    std::lock_guard lock(mutex_);
    const TimePoint now = clock_.now();
    PilotInput in{cmd.surge(), cmd.sway(), cmd.heave(), cmd.yaw(), cmd.gain(),
                  static_cast<Source>(static_cast<int>(cmd.source())), cmd.hdr().seq()};
    if (!controller_.on_pilot_input(in, now)) {
        // A broken source sends at 20-50 Hz: say it once, then every 100th, not every time.
        const auto rejected = controller_.status().rejected_commands;
        if (rejected == 1 || rejected % 100 == 0) {
            spdlog::warn("rejected pilot command #{} from source {}: NaN, infinite or out of range ({} rejected so far)",
                         cmd.hdr().seq(), static_cast<int>(cmd.source()), rejected);
        }
        publish_status_locked(now, true);
        return;
    }
    cycle_locked(now);
}

void PropulsionNode::on_arm(const msg::ArmRequest& req) {
    std::lock_guard lock(mutex_);
    const TimePoint now = clock_.now();
    status_msg_.last_request_id(req.request_id());
    if (req.action() == msg::ARM_ACTION_ARM) {
        if (output_fault_) {
            spdlog::warn("arm refused: the thruster output has failed");
        } else if (auto refusal = controller_.arm(now)) {
            spdlog::warn("arm request from '{}' refused: {}", req.requester().to_string(), *refusal);
        } else {
            spdlog::info("armed by '{}'", req.requester().to_string());
        }
    } else if (req.action() == msg::ARM_ACTION_DISARM) {
        controller_.disarm();
        spdlog::info("disarmed by '{}'", req.requester().to_string());
    }
    cycle_locked(now);
    publish_status_locked(now, true);
}

void PropulsionNode::cycle_locked(TimePoint now) {
    const bool was_armed = controller_.status().armed;
    Outputs out = controller_.update(now);
    if (was_armed && !out.armed) {
        spdlog::warn("disarmed: pilot input lost for longer than the disarm timeout");
    }
    try {
        if (!output_fault_) {
            output_.write(out.pwm_us);
        }
    } catch (const OutputError& e) {
        output_fault_ = true;
        controller_.disarm();
        out = controller_.update(now);
        spdlog::error("thruster output failed, disarmed: {}", e.what());
        health_.set(msg::HEALTH_ERROR, std::string("thruster output failed: ") + e.what());
    }
    outputs_msg_.armed(out.armed);
    outputs_msg_.command_seq(out.command_seq);
    for (std::size_t i = 0; i < out.efforts.size(); ++i) {
        auto& t = outputs_msg_.thrusters()[i];
        t.effort(static_cast<float>(out.efforts[i]));
        t.pwm_us(out.pwm_us[i]);
        t.saturated(out.saturated[i]);
    }
    outputs_writer_.publish(outputs_msg_);
    publish_status_locked(now, false);
}

void PropulsionNode::publish_status_locked(TimePoint now, bool force) {
    const Status& s = controller_.status();
    if (!force && s == last_status_ && now - last_status_publish_ < kStatusPeriod) {
        return;
    }
    last_status_ = s;
    last_status_publish_ = now;
    status_msg_.armed(s.armed);
    status_msg_.failsafe_active(s.failsafe_active || output_fault_);
    status_msg_.failsafe_reason(output_fault_ ? msg::FAILSAFE_OUTPUT_FAULT
                                : s.failsafe_reason == FailsafeReason::PilotLoss ? msg::FAILSAFE_PILOT_LOSS
                                                                                 : msg::FAILSAFE_NONE);
    status_msg_.active_source(static_cast<msg::PilotSource>(static_cast<int>(s.active_source)));
    status_msg_.gain(static_cast<float>(s.gain));
    status_msg_.saturated(s.saturated);
    status_msg_.last_refusal(s.last_refusal.substr(0, 96));
    status_msg_.rejected_commands(s.rejected_commands);
    status_writer_.publish(status_msg_);
}

void PropulsionNode::run(const ShutdownSignal& shutdown) {
    health_.set(msg::HEALTH_OK, "backend " + output_.name() + ", disarmed");
    Ticker ticker(clock_, period_);
    bool last_armed = false;
    while (!shutdown.requested()) {
        {
            std::lock_guard lock(mutex_);
            cycle_locked(clock_.now());
            const bool armed = controller_.status().armed;
            if (armed != last_armed && !output_fault_) {
                health_.set(msg::HEALTH_OK, "backend " + output_.name() + (armed ? ", armed" : ", disarmed"));
                last_armed = armed;
            }
        }
        ticker.wait_next();
    }
    std::lock_guard lock(mutex_);
    controller_.disarm();
    cycle_locked(clock_.now());
    publish_status_locked(clock_.now(), true);
    spdlog::info("disarmed for shutdown; all thrusters neutral");
}

}  // namespace tritonz::propulsion
