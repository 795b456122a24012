#pragma once
// What the water does to the vehicle besides drag: a steady current and waves. The wave force is
// a sinusoid along the wave direction with a mean part (the drift a wave train exerts on a
// bluff body), switched on at `onset_s`, as the paper's trial 4 induced waves during the run.
// A wave's water moves in orbits: the vertical force is a sinusoid a quarter period later, of
// its own amplitude at the surface, fading with depth as exp(-k depth) (deep water, k = 4 pi^2 /
// (g T^2)); off the centre of the frame the horizontal force also turns it (a yaw moment).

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
    double wave_heave_amplitude_n = 0.0;  // at the surface, + down
    double wave_yaw_amplitude_nm = 0.0;   // in phase with the horizontal force's swing
};

DisturbanceParams load_disturbances(const ConfigSection& section);

Environment environment_at(const DisturbanceParams& p, double time_s);

}  // namespace tritonz::sim
