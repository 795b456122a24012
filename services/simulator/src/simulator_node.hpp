#pragma once
// Wires the simulator to the data space: propulsion/thrusters in, sim/ground_truth out, in real
// time; sim/sensors at 20 Hz and sim/navigation at the ground truth's rate for the sim backends.

#include <mutex>
#include <vector>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/heartbeat.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/runtime/health.hpp"
#include "tritonz/runtime/participant.hpp"
#include "tritonz/sim/simulator.hpp"

namespace tritonz::sim {

class SimulatorNode {
public:
    SimulatorNode(Participant& participant, Simulator& simulator, Clock& clock);
    // Runs until shutdown is requested or `duration_s` of real time has passed (0: no limit).
    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat, double duration_s);

private:
    void on_outputs(const msg::ThrusterOutputs& outputs);
    void on_control(const msg::SimControl& control);
    std::vector<double> current_efforts(TimePoint now);

    // State first (see service_main.hpp for the node shape).
    Simulator& sim_;
    Clock& clock_;
    std::mutex sim_mutex_;  // the physics, between the loop and sim/control requests
    std::mutex mutex_;      // what the outputs reader hands the loop
    std::vector<double> efforts_;
    TimePoint last_outputs_{0};
    bool have_outputs_ = false;
    bool armed_ = false;
    std::vector<std::string> unknown_thrusters_;
    // Writers next.
    HealthReporter health_;
    Writer<msg::VehicleState> state_writer_;
    Writer<msg::SimSensors> sensors_writer_;
    Writer<msg::SimNavigation> navigation_writer_;
    // Readers last: created after, and destroyed before, everything their callbacks touch.
    Reader<msg::ThrusterOutputs> outputs_reader_;
    Reader<msg::SimControl> control_reader_;
    Reader<msg::GripperState> gripper_reader_;
};

}  // namespace tritonz::sim
