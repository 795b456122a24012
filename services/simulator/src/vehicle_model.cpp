#include "tritonz/sim/vehicle_model.hpp"

#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace tritonz::sim {

VehicleParams load_vehicle_params(const ConfigSection& physics) {
    VehicleParams p;
    const double m = physics.required_number("mass_kg", 0.1, 1000.0);
    const double iz = physics.required_number("yaw_inertia_kgm2", 0.001, 1000.0);
    const auto added = physics.section("added_mass");
    const double xu = added.number("surge_kg", 0.0, 0.0, 1000.0);
    const double yv = added.number("sway_kg", 0.0, 0.0, 1000.0);
    const double nr = added.number("yaw_kgm2", 0.0, 0.0, 1000.0);
    const double zw = added.number("heave_kg", 0.0, 0.0, 1000.0);
    const auto coupling = physics.section("mass_coupling");
    const double m12 = coupling.number("m12_kg", 0.0, -100.0, 100.0);
    const double m16 = coupling.number("m16_kgm", 0.0, -100.0, 100.0);
    const double m26 = coupling.number("m26_kgm", 0.0, -100.0, 100.0);
    p.mass << m + xu, m12, m16, m12, m + yv, m26, m16, m26, iz + nr;
    if (p.mass.determinant() <= 0) {
        physics.fail("mass_coupling", "makes the mass matrix singular or not positive");
    }

    const auto quad = physics.section("quadratic_drag");
    p.drag_surge = Eigen::Matrix3d::Zero();
    p.drag_sway = Eigen::Matrix3d::Zero();
    p.drag_yaw = Eigen::Matrix3d::Zero();
    p.drag_surge(0, 0) = quad.required_number("surge_ns2pm2", 0.0, 1e5);
    p.drag_sway(1, 1) = quad.required_number("sway_ns2pm2", 0.0, 1e5);
    p.drag_yaw(2, 2) = quad.required_number("yaw_nms2", 0.0, 1e5);
    p.heave_drag_quadratic = quad.required_number("heave_ns2pm2", 0.0, 1e5);

    const auto lin = physics.section("linear_drag");
    p.drag_linear = Eigen::Matrix3d::Zero();
    p.drag_linear(0, 0) = lin.number("surge_nspm", 0.0, 0.0, 1e4);
    p.drag_linear(1, 1) = lin.number("sway_nspm", 0.0, 0.0, 1e4);
    p.drag_linear(2, 2) = lin.number("yaw_nms", 0.0, 0.0, 1e4);
    p.heave_drag_linear = lin.number("heave_nspm", 0.0, 0.0, 1e4);

    p.yaw_bias_nm = physics.number("yaw_bias_nm", 0.0, -10.0, 10.0);
    p.heave_mass_kg = m + zw;
    p.weight_n = physics.number("weight_n", m * 9.81, 0.0, 1e5);
    p.buoyancy_n = physics.required_number("buoyancy_n", 0.0, 1e5);
    return p;
}

VehicleModel::VehicleModel(VehicleParams params)
    : params_(std::move(params)), mass_inverse_(params_.mass.inverse()) {}

VehicleModel::Vec8 VehicleModel::derivative(const Vec8& x, const BodyWrench& thrust, const Environment& env) const {
    // x = [north, east, heading, u, v, r, depth, w]
    const double psi = x(2);
    const double c = std::cos(psi);
    const double s = std::sin(psi);
    const Eigen::Vector3d nu(x(3), x(4), x(5));

    // Drag and Coriolis act on velocity relative to the water.
    const Eigen::Vector2d current_body(c * env.current_ned_mps.x() + s * env.current_ned_mps.y(),
                                       -s * env.current_ned_mps.x() + c * env.current_ned_mps.y());
    const Eigen::Vector3d nr(nu(0) - current_body.x(), nu(1) - current_body.y(), nu(2));

    const Eigen::Matrix3d& M = params_.mass;
    // Fossen's Coriolis-centripetal matrix for a symmetric M in surge, sway, yaw: skew-symmetric,
    // so it moves energy between axes without creating any.
    const double a = M(1, 1) * nr(1) + M(1, 2) * nr(2);
    const double b = M(0, 0) * nr(0) + M(0, 1) * nr(1) + M(0, 2) * nr(2);
    Eigen::Matrix3d C;
    C << 0, 0, -a, 0, 0, b, a, -b, 0;
    const Eigen::Matrix3d D = std::abs(nr(0)) * params_.drag_surge + std::abs(nr(1)) * params_.drag_sway +
                              std::abs(nr(2)) * params_.drag_yaw + params_.drag_linear;
    const Eigen::Vector3d bias(0, 0, params_.yaw_bias_nm);

    const Eigen::Vector2d ext_body(c * env.force_ned_n.x() + s * env.force_ned_n.y(),
                                   -s * env.force_ned_n.x() + c * env.force_ned_n.y());
    const Eigen::Vector3d tau(thrust.surge_n + ext_body.x(), thrust.sway_n + ext_body.y(), thrust.yaw_nm + env.yaw_moment_nm);
    const Eigen::Vector3d nu_dot = mass_inverse_ * (tau - C * nr - D * nr - bias);

    // Heave: weight pulls down (+z), buoyancy up.
    const double w = x(7);
    const double wave_heave_n = env.heave_force_surface_n * std::exp(-env.wave_number_per_m * std::max(0.0, x(6)));
    double w_dot = (thrust.heave_n + wave_heave_n + params_.weight_n - params_.buoyancy_n -
                    params_.heave_drag_quadratic * std::abs(w) * w - params_.heave_drag_linear * w) /
                   params_.heave_mass_kg;

    Vec8 dx;
    dx << c * nu(0) - s * nu(1), s * nu(0) + c * nu(1), nu(2), nu_dot(0), nu_dot(1), nu_dot(2), w, w_dot;
    return dx;
}

void VehicleModel::step(double dt, const BodyWrench& thrust, const Environment& env) {
    Vec8 x;
    x << state_.north_m, state_.east_m, state_.heading_rad, state_.u, state_.v, state_.r, state_.depth_m, state_.w;
    const Vec8 k1 = derivative(x, thrust, env);
    const Vec8 k2 = derivative(x + 0.5 * dt * k1, thrust, env);
    const Vec8 k3 = derivative(x + 0.5 * dt * k2, thrust, env);
    const Vec8 k4 = derivative(x + dt * k3, thrust, env);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);

    state_.north_m = x(0);
    state_.east_m = x(1);
    state_.heading_rad = std::remainder(x(2), 2 * std::numbers::pi);
    state_.u = x(3);
    state_.v = x(4);
    state_.r = x(5);
    state_.depth_m = x(6);
    state_.w = x(7);
    // The surface: a positively buoyant vehicle floats there instead of flying out of the water.
    if (state_.depth_m < 0) {
        state_.depth_m = 0;
        state_.w = std::max(0.0, state_.w);
    }
}

}  // namespace tritonz::sim
