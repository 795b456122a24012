#pragma once
// The simulated TritonZ: frame geometry, one thruster model per thruster, the vehicle model and
// the disturbances, stepped at a fixed dt. Pure computation: the DDS node feeds it efforts and
// publishes its state; tests step it faster than real time.

#include <string>
#include <vector>

#include "tritonz/common/frame.hpp"
#include "tritonz/sim/disturbances.hpp"
#include "tritonz/sim/navigation_sensors.hpp"
#include "tritonz/sim/sensor_model.hpp"
#include "tritonz/sim/thruster_model.hpp"
#include "tritonz/sim/vehicle_model.hpp"

namespace tritonz::sim {

struct SimConfig {
    Frame frame;
    VehicleParams vehicle;
    ThrusterParams thruster;
    DisturbanceParams disturbances;
    double step_s = 0.005;
    double publish_rate_hz = 50.0;
    double output_timeout_s = 0.5;   // ESCs stop when their signal is gone this long
    double start_depth_m = 0.5;
    std::string scenario_dir;        // where sim/control finds scenarios by name
    std::string scenario_name;       // the active scenario's file stem, e.g. "still"
    SensorModelParams sensors;
    NavigationSensorParams navigation;
};

// Reads the simulator config; `frame_file` and `scenario_file` inside it are relative to its
// folder. An explicit scenario file (e.g. waves.yaml) replaces the one the config names.
SimConfig load_sim_config(const std::string& path, const std::string& scenario_override = "");
DisturbanceParams load_scenario_file(const std::string& path);

class Simulator {
public:
    explicit Simulator(SimConfig config);

    // Efforts in frame order, [-1, 1] each; anything else counts as neutral.
    void set_efforts(const std::vector<double>& efforts);
    void step();  // advances by config.step_s
    void run_for(double seconds);
    // Back to the start pose at rest, thrusters spun down; simulated time keeps running.
    void reset();
    void set_disturbances(const DisturbanceParams& d, std::string name = "") {
        config_.disturbances = d;
        config_.scenario_name = std::move(name);
        disturbance_start_s_ = time_s_;
    }

    double time_s() const { return time_s_; }
    const VehicleState& state() const { return model_.state(); }
    const SimConfig& config() const { return config_; }
    BodyWrench wrench() const { return wrench_; }
    SensorModel& sensors() { return sensors_; }
    const NavigationSensors& navigation() const { return navigation_; }

private:
    SimConfig config_;
    VehicleModel model_;
    Eigen::Matrix<double, 4, Eigen::Dynamic> wrench_matrix_;  // from the frame, fixed
    std::vector<ThrusterModel> thrusters_;
    std::vector<double> efforts_;
    SensorModel sensors_;
    NavigationSensors navigation_;
    BodyWrench wrench_;
    long steps_ = 0;
    double disturbance_start_s_ = 0.0;  // scenario times (wave onset) count from here
    double time_s_ = 0.0;
};

}  // namespace tritonz::sim
