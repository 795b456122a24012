#include "tritonz/sim/navigation_sensors.hpp"

#include <cmath>
#include <numbers>

namespace tritonz::sim {

namespace {
constexpr double kGravity = 9.80665;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

ChannelParams load_channel(const ConfigSection& s, ChannelParams p, double max_noise) {
    p.rate_hz = s.number("rate_hz", p.rate_hz, 1, 1000);
    p.lag_s = s.number("lag_s", p.lag_s, 0, 5);
    p.noise = s.number("noise", p.noise, 0, max_noise);
    p.bias = s.number("bias", p.bias, -max_noise, max_noise);
    return p;
}
}  // namespace

NavigationSensorParams load_navigation_sensor_params(const ConfigSection& root) {
    NavigationSensorParams p;
    const auto s = root.section("navigation_sensors");
    p.air_pressure_pa = s.number("air_pressure_pa", p.air_pressure_pa, 80'000, 110'000);
    p.water_density_kgpm3 = s.number("water_density_kgpm3", p.water_density_kgpm3, 990, 1050);
    p.pressure = load_channel(s.section("pressure_pa"), p.pressure, 10'000);
    p.heading = load_channel(s.section("heading_deg"), p.heading, 30);
    p.attitude = load_channel(s.section("roll_pitch_deg"), p.attitude, 30);
    p.yaw_rate = load_channel(s.section("yaw_rate_dps"), p.yaw_rate, 100);
    p.seed = static_cast<unsigned>(s.integer("seed", p.seed, 0, 1'000'000));
    return p;
}

NavigationSensors::NavigationSensors(NavigationSensorParams p)
    : p_(p), random_(p.seed), pressure_(p.pressure), heading_(p.heading), roll_(p.attitude), pitch_(p.attitude),
      yaw_rate_(p.yaw_rate) {}

void NavigationSensors::sample(Channel& c, double t_s, double truth) {
    if (t_s + 1e-9 >= c.next_sample_s) {
        double noise = 0;
        if (c.p.noise > 0) {
            noise = std::normal_distribution<double>(0.0, c.p.noise)(random_);
        }
        c.pending.emplace_back(t_s, truth + c.p.bias + noise);
        // Sample times stay on the channel's grid, so the rate does not drift with the steps.
        c.next_sample_s = std::max(c.next_sample_s + 1.0 / c.p.rate_hz, t_s);
    }
    while (!c.pending.empty() && c.pending.front().first + c.p.lag_s <= t_s + 1e-9) {
        c.out = c.pending.front().second;
        c.pending.pop_front();
    }
}

void NavigationSensors::step(double t_s, const TrueNavigation& truth) {
    const double depth = std::max(0.0, truth.depth_m);  // above the surface it reads the air
    sample(pressure_, t_s, p_.air_pressure_pa + p_.water_density_kgpm3 * kGravity * depth);
    sample(heading_, t_s, truth.heading_rad * kDegPerRad);
    sample(roll_, t_s, 0.0);
    sample(pitch_, t_s, 0.0);
    sample(yaw_rate_, t_s, truth.yaw_rate_radps * kDegPerRad);
    if (!pressure_.out || !heading_.out || !roll_.out || !pitch_.out || !yaw_rate_.out) {
        return;
    }
    NavigationReading r;
    r.pressure_pa = std::max(0.0, *pressure_.out);
    r.heading_deg = std::fmod(*heading_.out, 360.0);
    if (r.heading_deg < 0) {
        r.heading_deg += 360.0;
    }
    r.roll_deg = *roll_.out;
    r.pitch_deg = *pitch_.out;
    r.yaw_rate_dps = *yaw_rate_.out;
    out_ = r;
}

}  // namespace tritonz::sim
