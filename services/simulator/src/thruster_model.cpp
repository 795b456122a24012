#include "tritonz/sim/thruster_model.hpp"

#include <algorithm>
#include <cmath>

namespace tritonz::sim {

ThrusterParams load_thruster_params(const ConfigSection& section) {
    ThrusterParams p;
    p.max_forward_n = section.required_number("max_forward_n", 0.0, 1000.0);
    p.max_reverse_n = section.required_number("max_reverse_n", 0.0, 1000.0);
    p.dead_band = section.number("dead_band", p.dead_band, 0.0, 0.5);
    p.time_constant_s = section.number("time_constant_s", p.time_constant_s, 0.0, 5.0);
    return p;
}

double ThrusterModel::steady_thrust(double effort) const {
    if (!std::isfinite(effort)) {
        return 0.0;
    }
    effort = std::clamp(effort, -1.0, 1.0);
    if (std::abs(effort) < params_.dead_band) {
        return 0.0;
    }
    // Rescaled so thrust rises from zero at the edge of the dead band to full at +-1.
    const double span = (std::abs(effort) - params_.dead_band) / (1.0 - params_.dead_band);
    return effort > 0 ? span * params_.max_forward_n : -span * params_.max_reverse_n;
}

double ThrusterModel::step(double effort, double dt) {
    const double target = steady_thrust(effort);
    if (params_.time_constant_s <= 0) {
        thrust_ = target;
    } else {
        thrust_ += (target - thrust_) * (1.0 - std::exp(-dt / params_.time_constant_s));
    }
    return thrust_;
}

}  // namespace tritonz::sim
