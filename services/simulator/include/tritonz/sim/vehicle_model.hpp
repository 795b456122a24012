#pragma once
// The paper's dynamics (section II, after Fossen): a coupled 3-DOF horizontal model
//   M v' + C(v) v + D(v) v + b = tau,  v = [u, v, r]
// with added mass in M, quadratic drag D(v) = |u| D1 + |v| D2 + |r| D6 (plus a small linear term
// that keeps low-speed behaviour sane), yaw bias b = [0, 0, b6]; and a separate 1-DOF heave model
// with buoyancy against weight. Roll and pitch are held level, as the paper assumes.

#include <Eigen/Core>

#include "tritonz/common/config.hpp"

namespace tritonz::sim {

struct VehicleParams {
    Eigen::Matrix3d mass;          // M: rigid body plus added mass, symmetric [kg, kg, kg m^2]
    Eigen::Matrix3d drag_surge;    // D1, multiplied by |u|
    Eigen::Matrix3d drag_sway;     // D2, multiplied by |v|
    Eigen::Matrix3d drag_yaw;      // D6, multiplied by |r|
    Eigen::Matrix3d drag_linear;   // D_L
    double yaw_bias_nm = 0.0;      // b6
    double heave_mass_kg = 0.0;    // rigid plus added mass in heave
    double heave_drag_quadratic = 0.0;  // N s^2 / m^2
    double heave_drag_linear = 0.0;     // N s / m
    double weight_n = 0.0;
    double buoyancy_n = 0.0;
};

VehicleParams load_vehicle_params(const ConfigSection& physics);

// Ground-relative state. World frame north/east/down; body frame x forward, y starboard, z down.
struct VehicleState {
    double north_m = 0, east_m = 0, depth_m = 0, heading_rad = 0;
    double u = 0, v = 0, r = 0, w = 0;  // body velocities [m/s, m/s, rad/s, m/s]
};

struct BodyWrench {
    double surge_n = 0, sway_n = 0, heave_n = 0, yaw_nm = 0;
};

struct Environment {
    Eigen::Vector2d current_ned_mps = Eigen::Vector2d::Zero();  // water velocity, world frame
    Eigen::Vector2d force_ned_n = Eigen::Vector2d::Zero();      // external force (waves), world frame
    double heave_force_surface_n = 0;  // + down, at the surface; exp(-k depth) below it
    double wave_number_per_m = 0;      // k
    double yaw_moment_nm = 0;          // + clockwise
};

class VehicleModel {
public:
    explicit VehicleModel(VehicleParams params);
    // One RK4 step of dt with thrust and environment held constant over the step.
    void step(double dt, const BodyWrench& thrust, const Environment& env);
    const VehicleState& state() const { return state_; }
    void set_state(const VehicleState& s) { state_ = s; }
    const VehicleParams& params() const { return params_; }

private:
    using Vec8 = Eigen::Matrix<double, 8, 1>;
    Vec8 derivative(const Vec8& x, const BodyWrench& thrust, const Environment& env) const;

    VehicleParams params_;
    Eigen::Matrix3d mass_inverse_;
    VehicleState state_;
};

}  // namespace tritonz::sim
