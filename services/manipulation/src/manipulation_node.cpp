#include "manipulation_node.hpp"

#include <spdlog/spdlog.h>

#include "tritonz/common/enum_mirror.hpp"
#include "tritonz/hardware/hardware_error.hpp"
#include "tritonz/runtime/message_fields.hpp"

namespace tritonz::manipulation {

namespace {
using std::pair;
constexpr std::array kActions{pair{Action::Stop, msg::GRIPPER_ACTION_STOP}, pair{Action::Open, msg::GRIPPER_ACTION_OPEN},
                              pair{Action::Close, msg::GRIPPER_ACTION_CLOSE},
                              pair{Action::Position, msg::GRIPPER_ACTION_POSITION}};
static_assert(enum_mirrors(kActions, msg::kGripperActionNames.size()));
constexpr Duration kStatePeriod = std::chrono::milliseconds(50);
}  // namespace

ManipulationNode::ManipulationNode(Participant& participant, GripperController& controller, ServoOutput& servo,
                                   Clock& clock, double rate_hz)
    : controller_(controller),
      servo_(servo),
      clock_(clock),
      period_(from_seconds(1.0 / rate_hz)),
      written_us_(controller.status().pulse_us),
      health_(participant, "manipulation"),
      state_writer_(participant.make_writer(topics::manipulation_state)) {
    state_msg_.backend(servo.name());
    health_.yield_to_older(participant, "two gripper services would send one servo two pulses");
    command_reader_ = participant.make_reader(topics::manipulation_command,
                                              [this](const msg::GripperCommand& c) { on_command(c); });
    if (servo.name() == "sim") {
        sim_reader_ = participant.make_reader(topics::sim_sensors, [this](const msg::SimSensors& s) {
            std::lock_guard lock(mutex_);
            controller_.on_feedback(s.gripper_position(), clock_.now());
        });
    }
}

void ManipulationNode::on_command(const msg::GripperCommand& cmd) {
    std::lock_guard lock(mutex_);
    const TimePoint now = clock_.now();
    GripperCommandIn in;
    const bool action_known = enum_in_range(cmd.action(), kActions.size());
    in.action = action_known ? mirror<Action>(cmd.action()) : static_cast<Action>(-1);
    in.position = cmd.position();
    in.speed = cmd.speed();
    in.source = static_cast<int>(cmd.source());
    if (!controller_.on_command(in, now)) {
        const auto n = controller_.status().rejected_commands;
        if (n == 1 || n % 100 == 0) {
            spdlog::warn("rejected gripper command #{}: NaN, out of range or unknown action ({} rejected so far)",
                         cmd.hdr().seq(), n);
        }
        return;
    }
    cycle_locked(now, false);
}

void ManipulationNode::cycle_locked(TimePoint now, bool publish) {
    const GripperStatus& s = controller_.update(now);
    if (!output_failed_ && s.pulse_us != written_us_) {
        try {
            servo_.write(s.pulse_us);
            written_us_ = s.pulse_us;
        } catch (const hardware::HardwareError& e) {
            output_failed_ = true;
            spdlog::error("gripper servo output failed: {}", e.what());
            health_.set(msg::HEALTH_ERROR, std::string("servo output failed: ") + e.what());
        }
    }
    if (!publish) {
        return;
    }
    state_msg_.position(static_cast<float>(s.position));
    state_msg_.target(static_cast<float>(s.target));
    state_msg_.pwm_us(written_us_);
    state_msg_.moving(s.moving);
    state_msg_.stalled(s.stalled);
    state_msg_.at_end_stop(s.at_end_stop);
    state_msg_.feedback(s.feedback);
    state_msg_.source(enum_in_range(s.source, msg::kPilotSourceNames.size()) ? static_cast<msg::PilotSource>(s.source)
                                                                             : msg::PILOT_SOURCE_NONE);
    state_writer_.publish(state_msg_);
}

void ManipulationNode::run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) {
    health_.set(msg::HEALTH_OK, "backend " + servo_.name());
    Ticker ticker(clock_, period_);
    TimePoint last_publish{0};
    bool was_stalled = false;
    while (!shutdown.requested()) {
        heartbeat.beat();
        {
            std::lock_guard lock(mutex_);
            if (health_.yield_reason()) {
                break;
            }
            const TimePoint now = clock_.now();
            const bool publish = now - last_publish >= kStatePeriod;
            cycle_locked(now, publish);
            if (publish) {
                last_publish = now;
            }
            const bool stalled = controller_.status().stalled;
            if (stalled && !was_stalled) {
                spdlog::info("gripper stalled at {:.2f}: holding an object", controller_.status().position);
            }
            was_stalled = stalled;
        }
        ticker.wait_next();
    }
    // The pulse stays as it is: the servo keeps holding after this process is gone.
    spdlog::info("stopping; the servo keeps its last pulse ({} us) and holds", written_us_);
    if (const auto reason = health_.yield_reason()) {
        throw std::runtime_error(*reason);
    }
}

}  // namespace tritonz::manipulation
