#pragma once
// What a pressure sensor (MS5837-30BA) and an IMU (BNO055) on the simulated vehicle would read:
// each samples the true state at its own rate, hands out the sample after its lag, and adds its
// bias and white noise (seeded, so a run repeats). Roll and pitch are the model's (it has none:
// 0) plus noise. Units as the chips report them, so sensing's sim backends read them as the
// Linux backends read the chips. Pure computation, stepped by the simulator node.

#include <deque>
#include <optional>
#include <random>

#include "tritonz/common/config.hpp"

namespace tritonz::sim {

struct ChannelParams {
    double rate_hz = 50;
    double lag_s = 0;
    double noise = 0;  // standard deviation, in the channel's unit
    double bias = 0;
};

struct NavigationSensorParams {
    double air_pressure_pa = 101'325;
    double water_density_kgpm3 = 997;
    ChannelParams pressure{50, 0.02, 20, 0};  // Pa: 20 Pa is 2 mm of water
    ChannelParams heading{100, 0.01, 0.1, 0};  // degrees
    ChannelParams attitude{100, 0.01, 0.1, 0};  // roll and pitch, degrees
    ChannelParams yaw_rate{100, 0.01, 0.1, 0};  // deg/s
    unsigned seed = 1;
};

// The `navigation_sensors` section of sim.yaml (every key optional).
NavigationSensorParams load_navigation_sensor_params(const ConfigSection& root);

struct NavigationReading {
    double pressure_pa = 0;
    double heading_deg = 0;  // [0, 360)
    double roll_deg = 0, pitch_deg = 0;
    double yaw_rate_dps = 0;  // clockwise +
};

struct TrueNavigation {
    double depth_m = 0;
    double heading_rad = 0;
    double yaw_rate_radps = 0;
};

class NavigationSensors {
public:
    explicit NavigationSensors(NavigationSensorParams p);
    // The true state at simulated time `t_s` (called at least as often as the fastest channel).
    void step(double t_s, const TrueNavigation& truth);
    // What the chips would give now; empty until each channel's first sample has passed its lag.
    std::optional<NavigationReading> reading() const { return out_; }

private:
    struct Channel {
        explicit Channel(ChannelParams params) : p(params) {}
        ChannelParams p;
        double next_sample_s = 0;
        std::deque<std::pair<double, double>> pending;  // (sampled at, value with noise)
        std::optional<double> out;
    };
    void sample(Channel& c, double t_s, double truth);

    NavigationSensorParams p_;
    std::mt19937 random_;
    Channel pressure_, heading_, roll_, pitch_, yaw_rate_;
    std::optional<NavigationReading> out_;
};

}  // namespace tritonz::sim
