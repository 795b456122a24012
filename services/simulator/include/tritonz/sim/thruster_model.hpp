#pragma once
// A small BLDC thruster as the vehicle feels it: no thrust inside the ESC dead band, less thrust
// in reverse than forward (the props are pitched for forward), and a first-order lag in spin-up.

#include "tritonz/common/config.hpp"

namespace tritonz::sim {

struct ThrusterParams {
    double max_forward_n = 0.4;
    double max_reverse_n = 0.3;
    double dead_band = 0.05;       // |effort| below this gives no thrust
    double time_constant_s = 0.15;
};

ThrusterParams load_thruster_params(const ConfigSection& section);

class ThrusterModel {
public:
    explicit ThrusterModel(ThrusterParams params) : params_(params) {}
    // Thrust the ESC would settle at for `effort` in [-1, 1].
    double steady_thrust(double effort) const;
    // Advances the lag by dt toward steady_thrust(effort) and returns the thrust now [N].
    double step(double effort, double dt);
    double thrust() const { return thrust_; }

private:
    ThrusterParams params_;
    double thrust_ = 0.0;
};

}  // namespace tritonz::sim
