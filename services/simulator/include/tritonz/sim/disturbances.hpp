#pragma once
// What the water does to the vehicle besides drag: a steady current and waves. The wave force is
// a sinusoid along the wave direction with a mean part (the drift a wave train exerts on a
// bluff body), switched on at `onset_s`, as the paper's trial 4 induced waves during the run.

#include <Eigen/Core>

#include "tritonz/common/config.hpp"
#include "tritonz/sim/vehicle_model.hpp"

namespace tritonz::sim {

struct DisturbanceParams {
    Eigen::Vector2d current_ned_mps = Eigen::Vector2d::Zero();
    bool waves = false;
    double wave_onset_s = 0.0;
    double wave_direction_rad = 0.0;   // direction the waves travel to, 0 north
    double wave_mean_force_n = 0.0;
    double wave_amplitude_n = 0.0;
    double wave_period_s = 2.0;
};

DisturbanceParams load_disturbances(const ConfigSection& section);

Environment environment_at(const DisturbanceParams& p, double time_s);

}  // namespace tritonz::sim
