#include "propulsion_node.hpp"

#include <numbers>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <optional>
#include <string>

#include "tritonz/common/enum_mirror.hpp"
#include "tritonz/runtime/message_fields.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::propulsion {

namespace {

constexpr Duration kStatusPeriod = std::chrono::milliseconds(100);  // status at least at 10 Hz
constexpr std::size_t kRecentAnswers = 4;  // the IDL bound of PropulsionStatus.recent_answers
// A propulsion that yields to an older one stays, disarmed and in error, long enough for the other
// and for `tritonz status` to see it (health is 1 Hz), then exits.
constexpr Duration kYieldLinger = std::chrono::seconds(2);

// The logic's enums mirror the IDL's value for value; a change on either side fails here.
using std::pair;
constexpr std::array kSources{pair{Source::None, msg::PILOT_SOURCE_NONE}, pair{Source::Topside, msg::PILOT_SOURCE_TOPSIDE},
                              pair{Source::Web, msg::PILOT_SOURCE_WEB}, pair{Source::Handheld, msg::PILOT_SOURCE_HANDHELD},
                              pair{Source::Autopilot, msg::PILOT_SOURCE_AUTOPILOT}, pair{Source::Test, msg::PILOT_SOURCE_TEST}};
constexpr std::array kReasons{pair{FailsafeReason::None, msg::FAILSAFE_NONE},
                              pair{FailsafeReason::PilotLoss, msg::FAILSAFE_PILOT_LOSS},
                              pair{FailsafeReason::Leak, msg::FAILSAFE_LEAK},
                              pair{FailsafeReason::LowBattery, msg::FAILSAFE_LOW_BATTERY},
                              pair{FailsafeReason::OverTemperature, msg::FAILSAFE_OVER_TEMPERATURE},
                              pair{FailsafeReason::OutputFault, msg::FAILSAFE_OUTPUT_FAULT},
                              pair{FailsafeReason::DuplicateService, msg::FAILSAFE_DUPLICATE_SERVICE},
                              pair{FailsafeReason::CriticalBattery, msg::FAILSAFE_CRITICAL_BATTERY},
                              pair{FailsafeReason::SensingLost, msg::FAILSAFE_SENSING_LOST},
                              pair{FailsafeReason::ControlStall, msg::FAILSAFE_CONTROL_STALL},
                              pair{FailsafeReason::PropulsionRestart, msg::FAILSAFE_PROPULSION_RESTART}};
constexpr std::array kModes{pair{Mode::Manual, msg::VEHICLE_MODE_MANUAL}, pair{Mode::DepthHold, msg::VEHICLE_MODE_DEPTH_HOLD},
                            pair{Mode::HeadingHold, msg::VEHICLE_MODE_HEADING_HOLD}, pair{Mode::Stabilize, msg::VEHICLE_MODE_STABILIZE}};
constexpr std::array kDofs{pair{DofIndex::Surge, msg::DOF_SURGE}, pair{DofIndex::Sway, msg::DOF_SWAY},
                           pair{DofIndex::Heave, msg::DOF_HEAVE}, pair{DofIndex::Yaw, msg::DOF_YAW}};
static_assert(enum_mirrors(kSources, msg::kPilotSourceNames.size()));
static_assert(enum_mirrors(kReasons, msg::kFailsafeReasonNames.size()));
static_assert(enum_mirrors(kModes, msg::kVehicleModeNames.size()));
static_assert(enum_mirrors(kDofs, msg::kDofNames.size()));

}  // namespace

PropulsionNode::PropulsionNode(Participant& participant, const Frame& frame, PropulsionController& controller,
                               SafetyMonitor& safety, PwmOutput& output, Clock& clock, double rate_hz, RunRecord& record)
    : participant_(participant),
      frame_(frame),
      controller_(controller),
      safety_(safety),
      output_(output),
      clock_(clock),
      period_(from_seconds(1.0 / rate_hz)),
      record_(record),
      health_(participant, "propulsion"),
      outputs_writer_(participant.make_writer(topics::propulsion_thrusters)),
      status_writer_(participant.make_writer(topics::propulsion_status)) {
    outputs_msg_.thrusters().resize(frame.thrusters.size());
    for (std::size_t i = 0; i < frame.thrusters.size(); ++i) {
        outputs_msg_.thrusters()[i].name(frame.thrusters[i].name);
    }
    for (const auto dof : controller.allocator().unachievable()) {
        status_msg_.unachievable_dofs().push_back(mirror<msg::Dof>(dof));
    }
    status_msg_.backend(output.name());
    if (const auto lost = record.predecessor_event()) {
        spdlog::warn("propulsion restarted: {}", *lost);
        controller.note_predecessor_lost(*lost, clock.now());
    }
    // Readers last: their callbacks use everything above.
    health_.watch_for_duplicates(participant, [this](const DuplicateService& d) { on_duplicate(d); });
    command_reader_ = participant.make_reader(topics::pilot_command, [this](const msg::PilotCommand& c, const SampleMeta& m) {
        on_command(c, m);
    });
    arm_reader_ = participant.make_reader(topics::propulsion_arm, [this](const msg::ArmRequest& r, const SampleMeta& m) {
        on_arm(r, m);
    });
    // What sensing reports; the control loop turns it into actions (cycle_locked).
    leak_reader_ = participant.make_reader(topics::sensing_leak, [this](const msg::Leak& l) {
        std::lock_guard lock(mutex_);
        safety_.on_leak(l.detected(), l.location().to_string(), clock_.now());
    });
    battery_reader_ = participant.make_reader(topics::sensing_battery, [this](const msg::Battery& b) {
        std::lock_guard lock(mutex_);
        safety_.on_battery(b.low(), b.critical(), b.remaining_pct(), clock_.now());
    });
    environment_reader_ = participant.make_reader(topics::sensing_environment, [this](const msg::Environment& e) {
        std::lock_guard lock(mutex_);
        safety_.on_environment(e.temperature_c(), e.valid(), clock_.now());
    });
    // What the holds hold on.
    depth_reader_ = participant.make_reader(topics::sensing_depth, [this](const msg::Depth& d) {
        std::lock_guard lock(mutex_);
        controller_.on_depth({d.depth_m(), d.valid()}, clock_.now());
    });
    attitude_reader_ = participant.make_reader(topics::sensing_attitude, [this](const msg::Attitude& a) {
        std::lock_guard lock(mutex_);
        controller_.on_heading({a.heading_rad(), a.yaw_rate_radps(), a.valid()}, clock_.now());
    });
}

void PropulsionNode::on_command(const msg::PilotCommand& cmd, const SampleMeta& meta) {
    // Outside mutex_: the directory has a lock of its own, taken by discovery's thread.
    const auto writer = participant_.remote_writer(meta.writer);
    std::lock_guard lock(mutex_);
    const TimePoint now = clock_.now();
    // Exclusive ownership delivers only the strongest live writer's samples: the writer of this
    // one is who drives, whatever its `source` field says.
    const auto now_in_control = writer.value_or(RemoteWriter{});
    const bool control_changed = !(now_in_control == in_control_);
    in_control_ = now_in_control;
    in_control_writer_ = meta.writer;
    PilotInput in{cmd.surge(), cmd.sway(), cmd.heave(), cmd.yaw(), cmd.gain(),
                  mirror<Source>(cmd.source()), cmd.hdr().seq()};
    // A source outside the enum (another vendor's program, a corrupt sample) is invalid input.
    in.source_known = enum_in_range(cmd.source(), kSources.size());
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
    if (control_changed) {
        publish_status_locked(now, true);  // who drives changed: every surface hears it now
    }
}

void PropulsionNode::on_duplicate(const DuplicateService& d) {
    std::lock_guard lock(mutex_);
    const TimePoint now = clock_.now();
    if (d.yields) {
        // Two propulsions fighting over one vehicle's thrusters: this one came second, so it goes.
        spdlog::error("{}; this one started later and stops", d.describe());
        yield_reason_ = d.describe() + "; this one started later and stopped";
        yield_at_ = now;
        controller_.block_arming("this propulsion is stopping: " + d.describe());
        health_due_ = {msg::HEALTH_ERROR, "duplicate: " + d.describe() + "; stopping"};
    } else {
        spdlog::error("{}: disarmed; the newer one stops by itself", d.describe());
    }
    controller_.safety_disarm(FailsafeReason::DuplicateService, "second propulsion (pid " + std::to_string(d.pid) + ")", now);
    cycle_locked(now);
    publish_status_locked(now, true);
}

void PropulsionNode::on_arm(const msg::ArmRequest& req, const SampleMeta& meta) {
    const auto writer = participant_.remote_writer(meta.writer);
    std::lock_guard lock(mutex_);
    const TimePoint now = clock_.now();
    const std::string who = req.requester().to_string();
    // Its participant as discovery announced it, not only the name the request gives itself.
    const std::string by = writer && !writer->participant.empty() ? writer->participant : who;
    // The same request through a second participant of one requester (see PilotRequest): answered
    // already, so it is announced again, not applied again (a late copy of an arm must not re-arm
    // after a disarm that came between). Id 0 names no request (a hand-written one): always applied.
    const auto& recent = status_msg_.recent_answers();
    if (req.request_id() != 0 && std::any_of(recent.begin(), recent.end(), [&](const msg::RequestAnswer& a) {
            return a.request_id() == req.request_id();
        })) {
        spdlog::info("request {} from '{}' again: answered already, not applied twice", req.request_id(), who);
        publish_status_locked(now, true);
        return;
    }
    status_msg_.last_request_id(req.request_id());
    const Requester requester = requester_of(req, meta);
    std::optional<std::string> refusal;
    switch (req.action()) {
        case msg::ARM_ACTION_ARM:
            if ((refusal = controller_.arm(now, requester))) {
                spdlog::warn("arm request from '{}' refused: {}", who, *refusal);
            } else {
                spdlog::info("armed by '{}'", who);
                status_msg_.armed_state_by(by);
                arm_request_applied_ = true;
            }
            break;
        case msg::ARM_ACTION_DISARM:
            controller_.disarm();
            spdlog::info("disarmed by '{}'", who);
            status_msg_.armed_state_by(by);
            arm_request_applied_ = true;
            break;
        case msg::ARM_ACTION_SET_MODE: {
            HoldTargets targets;
            if (req.set_depth_target()) {
                targets.depth_m = req.depth_target_m();
            }
            if (req.set_heading_target()) {
                targets.heading_rad = req.heading_target_rad();
            }
            if ((refusal = controller_.request_mode(mirror<Mode>(req.mode()), now, requester, targets))) {
                spdlog::warn("mode request from '{}' refused: {}", who, *refusal);
            } else {
                spdlog::info("mode {} by '{}'{}{}", msg::enum_short_name(req.mode()), who,
                             targets.depth_m ? fmt::format(", depth target {:.2f} m", *targets.depth_m) : "",
                             targets.heading_rad ? fmt::format(", heading target {:.1f} deg", *targets.heading_rad * 180 / std::numbers::pi) : "");
            }
            break;
        }
    }
    msg::RequestAnswer answer;
    answer.request_id(req.request_id());
    answer.accepted(!refusal);
    answer.refusal(refusal.value_or(""));  // the IDL bound truncates
    auto& answers = status_msg_.recent_answers();
    if (answers.size() >= kRecentAnswers) {
        answers.erase(answers.begin());
    }
    answers.push_back(answer);
    cycle_locked(now);
    publish_status_locked(now, true);
}

std::string PropulsionNode::carried_restart_locked() const {
    const auto& e = controller_.status().last_event;
    return e && e->reason == FailsafeReason::PropulsionRestart ? e->detail : std::string();
}

Requester PropulsionNode::requester_of(const msg::ArmRequest& req, const SampleMeta& meta) const {
    // In control: the program that drives (its arm writer shares the command writer's
    // participant: teleop, the web page, the gateway), or a tool on the same surface (`tritonz
    // arm` beside teleop, both TOPSIDE). The handheld or the web page beside teleop is not.
    const Source active = controller_.status().active_source;
    Requester r;
    r.in_control = same_participant(meta.writer, in_control_writer_) ||
                   (active != Source::None && mirror<Source>(req.source()) == active);
    r.in_control_is = describe_in_control(mirror<msg::PilotSource>(active), in_control_.participant, in_control_.strength);
    return r;
}

void PropulsionNode::cycle_locked(TimePoint now) {
    const SafetyDemand demand = safety_.update(now);
    if (demand.action != last_demand_.action || demand.condition != last_demand_.condition) {
        if (demand.action == SafetyAction::None) {
            spdlog::info("safety: clear ({} over); the pilot drives again from centred sticks",
                         condition_name(last_demand_.condition));
        } else if (demand.action == SafetyAction::Warn) {
            spdlog::warn("safety: {}", demand.detail);
        } else {
            spdlog::error("safety: {}", demand.detail);
        }
        last_demand_ = demand;
    }
    controller_.set_safety(demand, safety_.params().limit_gain, safety_.params().surface_heave, now);
    const bool was_armed = controller_.status().armed;
    Outputs out = controller_.update(now);
    if (was_armed && !out.armed) {
        const auto& e = controller_.status().last_event;
        spdlog::warn("disarmed: {}", e ? e->detail : std::string("by the controller"));
    }
    if (!output_failed_) {
        try {
            output_.write(out.pwm_us);
        } catch (const OutputError& e) {
            output_failed_ = true;
            controller_.on_output_fault(e.what(), now);
            out = controller_.update(now);
            spdlog::error("thruster output failed, disarmed: {}", e.what());
            health_due_ = {msg::HEALTH_ERROR, std::string("thruster output failed: ") + e.what()};
        }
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
    status_msg_.mode(mirror<msg::VehicleMode>(s.mode));
    status_msg_.failsafe_active(s.failsafe_active);
    status_msg_.failsafe_reason(mirror<msg::FailsafeReason>(s.failsafe_reason));
    status_msg_.active_source(mirror<msg::PilotSource>(s.active_source));
    const bool driving = s.pilot_live;
    status_msg_.in_control_by(driving ? in_control_.participant : std::string());
    status_msg_.in_control_strength(driving ? in_control_.strength : 0);
    if (s.armed != last_armed_ && !arm_request_applied_) {
        status_msg_.armed_state_by("propulsion");  // a safety action or a stall: last_event says which
    }
    last_armed_ = s.armed;
    arm_request_applied_ = false;
    status_msg_.gain(static_cast<float>(s.gain));
    status_msg_.saturated(s.saturated);
    status_msg_.last_refusal(s.last_refusal);  // the IDL bound truncates
    status_msg_.rejected_commands(s.rejected_commands);
    msg::SafetyEvent event;
    if (s.last_event) {
        // The logic's steady time, as the vehicle's wall clock, for people reading the status.
        event.stamp_ns(static_cast<std::uint64_t>(realtime_ns() - (now - s.last_event->when).count()));
        event.reason(mirror<msg::FailsafeReason>(s.last_event->reason));
        event.disarmed(s.last_event->disarmed);
        event.detail(s.last_event->detail);
    }
    status_msg_.last_event(event);
    status_msg_.depth_target_m(s.depth_target_m.value_or(0.0));
    status_msg_.depth_error_m(s.depth_error_m.value_or(0.0));
    double heading_target = s.heading_target_rad.value_or(0.0);
    if (heading_target < 0) {
        heading_target += 2 * std::numbers::pi;  // published as the attitude's heading: [0, 2 pi)
    }
    status_msg_.heading_target_rad(heading_target);
    status_msg_.heading_error_rad(s.heading_error_rad.value_or(0.0));
    status_msg_.heave_feed_forward(static_cast<float>(s.heave_feed_forward));
    status_msg_.holding_depth_on_pilot_loss(s.holding_depth_on_pilot_loss);
    status_writer_.publish(status_msg_);
}

void PropulsionNode::run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) {
    health_.set(msg::HEALTH_OK, "backend " + output_.name() + ", disarmed");
    Ticker ticker(clock_, period_);
    bool last_armed = false;
    while (!shutdown.requested()) {
        heartbeat.beat();
        std::optional<std::pair<msg::HealthState, std::string>> health;
        {
            std::lock_guard lock(mutex_);
            if (!yield_reason_.empty() && clock_.now() - yield_at_ > kYieldLinger) {
                break;
            }
            cycle_locked(clock_.now());
            const bool armed = controller_.status().armed;
            record_.update(armed, carried_restart_locked(), static_cast<std::int64_t>(realtime_ns()));
            // Not over an error: a failed output or a yield to an older propulsion says so until exit.
            if (armed != last_armed && !output_failed_ && yield_reason_.empty()) {
                health_due_ = {msg::HEALTH_OK, "backend " + output_.name() + (armed ? ", armed" : ", disarmed")};
                last_armed = armed;
            }
            health.swap(health_due_);
        }
        if (health) {
            health_.set(health->first, health->second);
        }
        ticker.wait_next();
    }
    std::lock_guard lock(mutex_);
    controller_.disarm();
    cycle_locked(clock_.now());
    publish_status_locked(clock_.now(), true);
    record_.update(false, carried_restart_locked(), static_cast<std::int64_t>(realtime_ns()));
    spdlog::info("disarmed for shutdown; all thrusters neutral");
    if (!yield_reason_.empty()) {
        throw std::runtime_error(yield_reason_);
    }
}

}  // namespace tritonz::propulsion
