// The simulated pressure sensor and IMU (navigation_sensors.hpp): pressure from depth, each
// channel's rate, lag, bias and noise, heading kept in [0, 360).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tritonz/sim/navigation_sensors.hpp"

namespace tritonz::sim {
namespace {

NavigationSensorParams quiet() {
    NavigationSensorParams p;
    p.pressure = {50, 0.0, 0, 0};
    p.heading = {100, 0.0, 0, 0};
    p.attitude = {100, 0.0, 0, 0};
    p.yaw_rate = {100, 0.0, 0, 0};
    return p;
}

TEST(SimNavigation, PressureIsTheAirPlusTheWaterAbove) {
    NavigationSensors s(quiet());
    s.step(0.0, {2.0, 0, 0});
    ASSERT_TRUE(s.reading());
    EXPECT_NEAR(s.reading()->pressure_pa, 101'325 + 997 * 9.80665 * 2.0, 1e-6);
    s.step(0.02, {-0.3, 0, 0});  // out of the water: the air alone
    EXPECT_NEAR(s.reading()->pressure_pa, 101'325, 1e-6);
}

TEST(SimNavigation, EachChannelSamplesAtItsRateAndArrivesAfterItsLag) {
    auto p = quiet();
    p.pressure.lag_s = 0.05;
    NavigationSensors s(p);
    const double step = 0.005;  // the physics step
    std::vector<double> depth_seen;
    for (int i = 0; i <= 40; ++i) {  // 0.2 s, depth = time in m
        const double t = i * step;
        s.step(t, {t, 0, 0});
        depth_seen.push_back(s.reading() ? (s.reading()->pressure_pa - 101'325) / (997 * 9.80665) : -1);
    }
    EXPECT_EQ(depth_seen[9], -1);            // 0.045 s: the first sample is still in flight
    EXPECT_NEAR(depth_seen[10], 0.0, 1e-9);  // 0.05 s: the sample of t = 0
    EXPECT_NEAR(depth_seen[13], 0.0, 1e-9);  // held: 50 Hz samples are 0.02 s apart
    EXPECT_NEAR(depth_seen[14], 0.02, 1e-9);
    EXPECT_NEAR(depth_seen[40], 0.14, 1e-9);  // 0.2 s: the sample of 0.14 s, 0.05 s late
}

TEST(SimNavigation, NoiseAndBiasHaveTheirConfiguredSizeAndRepeatWithTheSeed) {
    auto p = quiet();
    p.heading = {100, 0, 0.5, 2.0};
    NavigationSensors a(p), b(p);
    double sum = 0, sum2 = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const double t = i * 0.01;
        a.step(t, {1, std::numbers::pi / 2, 0});
        b.step(t, {1, std::numbers::pi / 2, 0});
        const double e = a.reading()->heading_deg - 90.0;
        sum += e;
        sum2 += e * e;
        ASSERT_EQ(a.reading()->heading_deg, b.reading()->heading_deg);
    }
    const double mean = sum / n;
    EXPECT_NEAR(mean, 2.0, 0.02);
    EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.5, 0.02);
}

TEST(SimNavigation, HeadingIsClockwiseFromNorthInZeroTo360) {
    NavigationSensors s(quiet());
    s.step(0.0, {1, -std::numbers::pi / 2, -0.5});  // facing west, turning anticlockwise
    EXPECT_NEAR(s.reading()->heading_deg, 270.0, 1e-9);
    EXPECT_NEAR(s.reading()->yaw_rate_dps, -0.5 * 180 / std::numbers::pi, 1e-9);
}

}  // namespace
}  // namespace tritonz::sim
