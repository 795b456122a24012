#include "tritonz/sim/disturbances.hpp"

#include <cmath>
#include <numbers>

namespace tritonz::sim {

DisturbanceParams load_disturbances(const ConfigSection& section) {
    DisturbanceParams p;
    const auto current = section.section("current");
    p.current_ned_mps = Eigen::Vector2d(current.number("north_mps", 0.0, -3.0, 3.0),
                                        current.number("east_mps", 0.0, -3.0, 3.0));
    const auto waves = section.section("waves");
    p.waves = waves.boolean("enabled", false);
    p.wave_onset_s = waves.number("onset_s", 0.0, 0.0, 3600.0);
    p.wave_direction_rad = waves.number("direction_deg", 180.0, -360.0, 360.0) * std::numbers::pi / 180.0;
    p.wave_mean_force_n = waves.number("mean_force_n", 0.0, -100.0, 100.0);
    p.wave_amplitude_n = waves.number("amplitude_n", 0.0, 0.0, 100.0);
    p.wave_period_s = waves.number("period_s", 2.0, 0.1, 60.0);
    p.wave_heave_amplitude_n = waves.number("heave_amplitude_n", 0.0, 0.0, 100.0);
    p.wave_yaw_amplitude_nm = waves.number("yaw_amplitude_nm", 0.0, 0.0, 100.0);
    return p;
}

Environment environment_at(const DisturbanceParams& p, double time_s) {
    Environment env;
    env.current_ned_mps = p.current_ned_mps;
    if (p.waves && time_s >= p.wave_onset_s) {
        const double phase = 2 * std::numbers::pi * (time_s - p.wave_onset_s) / p.wave_period_s;
        const double magnitude = p.wave_mean_force_n + p.wave_amplitude_n * std::sin(phase);
        env.force_ned_n = magnitude * Eigen::Vector2d(std::cos(p.wave_direction_rad), std::sin(p.wave_direction_rad));
        env.heave_force_surface_n = -p.wave_heave_amplitude_n * std::cos(phase);
        env.wave_number_per_m = 4 * std::numbers::pi * std::numbers::pi / (9.80665 * p.wave_period_s * p.wave_period_s);
        env.yaw_moment_nm = p.wave_yaw_amplitude_nm * std::sin(phase);
    }
    return env;
}

}  // namespace tritonz::sim
