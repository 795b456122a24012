#pragma once
// Wires GripperController to the data space and the servo: manipulation/command in (exclusive
// ownership, like pilot/command: the strongest live source drives), manipulation/state out at
// 20 Hz, and with the sim backend the jaws' position from sim/sensors.

#include <mutex>

#include "tritonz/common/heartbeat.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/manipulation/gripper_controller.hpp"
#include "tritonz/manipulation/servo_output.hpp"
#include "tritonz/runtime/health.hpp"
#include "tritonz/runtime/participant.hpp"

namespace tritonz::manipulation {

class ManipulationNode {
public:
    ManipulationNode(Participant& participant, GripperController& controller, ServoOutput& servo, Clock& clock,
                     double rate_hz);
    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat);

private:
    void on_command(const msg::GripperCommand& cmd);
    void cycle_locked(TimePoint now, bool publish);

    // State first (see service_main.hpp for the node shape).
    GripperController& controller_;
    ServoOutput& servo_;
    Clock& clock_;
    Duration period_;
    std::mutex mutex_;
    msg::GripperState state_msg_;
    std::uint16_t written_us_ = 0;
    bool output_failed_ = false;
    // Writers next.
    HealthReporter health_;
    Writer<msg::GripperState> state_writer_;
    // Readers last.
    Reader<msg::GripperCommand> command_reader_;
    Reader<msg::SimSensors> sim_reader_;
};

}  // namespace tritonz::manipulation
