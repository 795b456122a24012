#include "tritonz/sim/simulator.hpp"

#include <cmath>
#include <filesystem>

namespace tritonz::sim {

SimConfig load_sim_config(const std::string& path, const std::string& scenario_override) {
    SimConfig c;
    const auto root = ConfigSection::load_file(path);
    c.frame = load_frame_file(root.file_path("frame_file", "frame.yaml"));
    c.vehicle = load_vehicle_params(root.section("physics"));
    c.thruster = load_thruster_params(root.section("thrusters"));
    c.step_s = root.number("step_s", c.step_s, 1e-4, 0.05);
    c.publish_rate_hz = root.number("publish_rate_hz", c.publish_rate_hz, 1.0, 1000.0);
    c.output_timeout_s = root.number("output_timeout_s", c.output_timeout_s, 0.05, 10.0);
    c.start_depth_m = root.number("start_depth_m", c.start_depth_m, 0.0, 100.0);
    const std::string scenario = root.file_path("scenario_file", "");
    c.sensors = load_sensor_model_params(root);
    c.navigation = load_navigation_sensor_params(root);
    root.reject_unknown_keys();

    const std::string scenario_path = !scenario_override.empty() ? scenario_override
                                      : scenario;
    if (!scenario_path.empty()) {
        c.disturbances = load_scenario_file(scenario_path);
        c.scenario_name = std::filesystem::path(scenario_path).stem().string();
    }
    c.scenario_dir = (std::filesystem::path(path).parent_path() / "scenarios").string();
    return c;
}

DisturbanceParams load_scenario_file(const std::string& path) {
    const auto s = ConfigSection::load_file(path);
    s.text("description", "");
    DisturbanceParams d = load_disturbances(s);
    s.reject_unknown_keys();
    return d;
}

Simulator::Simulator(SimConfig config)
    : config_(std::move(config)),
      model_(config_.vehicle),
      wrench_matrix_(config_.frame.wrench_matrix()),
      thrusters_(config_.frame.thrusters.size(), ThrusterModel(config_.thruster)),
      efforts_(config_.frame.thrusters.size(), 0.0),
      sensors_(config_.sensors),
      navigation_(config_.navigation) {
    VehicleState s;
    s.depth_m = config_.start_depth_m;
    model_.set_state(s);
}

void Simulator::set_efforts(const std::vector<double>& efforts) {
    for (std::size_t i = 0; i < efforts_.size(); ++i) {
        const double e = i < efforts.size() ? efforts[i] : 0.0;
        efforts_[i] = std::isfinite(e) && std::abs(e) <= 1.0 ? e : 0.0;
    }
}

void Simulator::step() {
    const double dt = config_.step_s;
    Eigen::VectorXd thrust(static_cast<Eigen::Index>(thrusters_.size()));
    for (std::size_t i = 0; i < thrusters_.size(); ++i) {
        thrust(static_cast<Eigen::Index>(i)) = thrusters_[i].step(efforts_[i], dt);
    }
    const Eigen::Vector4d w = wrench_matrix_ * thrust;
    wrench_ = BodyWrench{w(0), w(1), w(2), w(3)};
    model_.step(dt, wrench_, environment_at(config_.disturbances, time_s_ - disturbance_start_s_));
    sensors_.step(dt, efforts_);
    ++steps_;
    time_s_ = static_cast<double>(steps_) * dt;  // no drift from summing dt
    const auto& st = model_.state();
    navigation_.step(time_s_, {st.depth_m, st.heading_rad, st.r});
}

void Simulator::reset() {
    VehicleState s;
    s.depth_m = config_.start_depth_m;
    model_.set_state(s);
    thrusters_.assign(config_.frame.thrusters.size(), ThrusterModel(config_.thruster));
    disturbance_start_s_ = time_s_;
}

void Simulator::run_for(double seconds) {
    const auto steps = static_cast<long>(std::llround(seconds / config_.step_s));
    for (long i = 0; i < steps; ++i) {
        step();
    }
}

}  // namespace tritonz::sim
