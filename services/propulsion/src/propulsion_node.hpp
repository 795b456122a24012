#pragma once
// Wires PropulsionController to the data space and to a PWM backend. Pilot commands are
// handled as they arrive (so a command reaches the thrusters within one DDS hop, not one
// control period later); the control loop runs the timeouts and keeps outputs flowing.

#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "tritonz/common/heartbeat.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/propulsion/propulsion_controller.hpp"
#include "tritonz/propulsion/pwm_output.hpp"
#include "tritonz/propulsion/run_record.hpp"
#include "tritonz/propulsion/safety_monitor.hpp"
#include "tritonz/runtime/health.hpp"
#include "tritonz/runtime/participant.hpp"

namespace tritonz::propulsion {

class PropulsionNode {
public:
    PropulsionNode(Participant& participant, const Frame& frame, PropulsionController& controller, SafetyMonitor& safety,
                   PwmOutput& output, Clock& clock, double rate_hz, RunRecord& record);
    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat);

private:
    void on_command(const msg::PilotCommand& cmd, const SampleMeta& meta);
    void on_arm(const msg::ArmRequest& req, const SampleMeta& meta);
    void on_duplicate(const DuplicateService& d);
    std::string carried_restart_locked() const;  // the restart event an arm has not cleared yet, or ""
    Requester requester_of(const msg::ArmRequest& req, const SampleMeta& meta) const;  // under mutex_
    void cycle_locked(TimePoint now);  // update, write the hardware, publish
    void publish_status_locked(TimePoint now, bool force);

    // State, and the mutex that guards it, first (see service_main.hpp for the node shape).
    Participant& participant_;  // for who a sample's writer is
    const Frame& frame_;
    PropulsionController& controller_;
    SafetyMonitor& safety_;
    SafetyDemand last_demand_;
    PwmOutput& output_;
    Clock& clock_;
    Duration period_;
    RunRecord& record_;
    std::mutex mutex_;
    msg::ThrusterOutputs outputs_msg_;
    msg::PropulsionStatus status_msg_;
    Status last_status_;
    TimePoint last_status_publish_{0};
    bool output_failed_ = false;  // stop writing to hardware that threw
    RemoteWriter in_control_;      // the writer of the last pilot command followed
    EntityId in_control_writer_;   // and its id: its participant is the program that drives
    bool last_armed_ = false;      // as last published: a change no request made is a safety action's
    bool arm_request_applied_ = false;
    std::string yield_reason_;    // set when a second propulsion older than this one is found
    TimePoint yield_at_{0};
    // A health change found under mutex_, written by run() after releasing it: a health write
    // reaches our own duplicate check's reader, and DDS must never be entered from a thread
    // holding what a listener callback waits for.
    std::optional<std::pair<msg::HealthState, std::string>> health_due_;
    // Writers next.
    HealthReporter health_;
    Writer<msg::ThrusterOutputs> outputs_writer_;
    Writer<msg::PropulsionStatus> status_writer_;
    // Readers last: created after, and destroyed before, everything their callbacks touch.
    Reader<msg::PilotCommand> command_reader_;
    Reader<msg::ArmRequest> arm_reader_;
    Reader<msg::Leak> leak_reader_;
    Reader<msg::Battery> battery_reader_;
    Reader<msg::Environment> environment_reader_;
    Reader<msg::Depth> depth_reader_;
    Reader<msg::Attitude> attitude_reader_;
};

}  // namespace tritonz::propulsion
