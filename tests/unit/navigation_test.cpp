// Sensing's depth and attitude (navigation.hpp): depth from pressure and the surface pressure,
// every reading that cannot be a measurement marked invalid with its reason, heading offsets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tritonz/hardware/fake_ms5837.hpp"
#include "tritonz/sensing/navigation.hpp"
#include "tritonz/sensing/navigation_backend.hpp"

namespace tritonz::sensing {
namespace {

using namespace std::chrono_literals;

Raw<PressureValue> pressure(double pa, double c = 12.0) { return {PressureValue{pa, c}, {}}; }

TEST(Depth, SurfacePressureIsTakenAtStartThenDepthFollowsTheDensity) {
    DepthParams p;
    p.surface_samples = 3;
    DepthEstimate depth(p);
    TimePoint t{0};
    depth.on_read(pressure(101'000), t);
    depth.on_read(pressure(101'200), t += 50ms);
    EXPECT_FALSE(depth.reading().valid);
    EXPECT_EQ(depth.reading().invalid_reason, "taking the surface pressure");
    const auto line = depth.on_read(pressure(101'100), t += 50ms);
    EXPECT_EQ(line, "surface pressure 101100 Pa (mean of 3 samples)");
    EXPECT_TRUE(depth.reading().valid);
    EXPECT_NEAR(depth.reading().depth_m, 0.0, 1e-12);
    // One metre of fresh water: rho g h = 997 * 9.80665 Pa.
    depth.on_read(pressure(101'100 + 997 * 9.80665, 11.5), t += 50ms);
    EXPECT_NEAR(depth.reading().depth_m, 1.0, 1e-9);
    EXPECT_DOUBLE_EQ(depth.reading().water_temperature_c, 11.5);
}

TEST(Depth, SeaWaterAndAFixedSurfacePressure) {
    DepthParams p;
    p.water_density_kgpm3 = 1029;
    p.surface_pressure_pa = 100'000;
    DepthEstimate depth(p);
    depth.on_read(pressure(100'000 + 2 * 1029 * 9.80665), TimePoint{0});
    EXPECT_TRUE(depth.reading().valid);
    EXPECT_NEAR(depth.reading().depth_m, 2.0, 1e-9);
}

TEST(Depth, StartedUnderwaterFallsBackToTheStandardAtmosphereAndSaysSo) {
    DepthParams p;
    p.surface_samples = 1;
    DepthEstimate depth(p);
    const auto line = depth.on_read(pressure(150'000), TimePoint{0});
    EXPECT_NE(line.find("started underwater?"), std::string::npos) << line;
    EXPECT_EQ(depth.surface_pressure_pa(), DepthEstimate::kStandardAtmospherePa);
    EXPECT_NEAR(depth.reading().depth_m, (150'000 - 101'325) / (997 * 9.80665), 1e-9);
}

TEST(Depth, AReadingThatCannotBeAMeasurementIsInvalidAndCounted) {
    DepthParams p;
    p.surface_pressure_pa = 101'325;
    DepthEstimate depth(p);
    TimePoint t{0};
    depth.on_read(pressure(111'000), t);
    ASSERT_TRUE(depth.reading().valid);
    const double good = depth.reading().depth_m;
    const std::pair<Raw<PressureValue>, const char*> bad[] = {
        {pressure(std::nan("")), "NaN"},
        {pressure(-5), "outside"},
        {pressure(3'500'000), "outside"},
        {pressure(111'000, 95.0), "water temperature"},
        {{std::nullopt, "MS5837 pressure sensor at 0x76: a conversion read 0"}, "conversion read 0"},
    };
    for (const auto& [reading, reason] : bad) {
        depth.on_read(reading, t += 50ms);
        EXPECT_FALSE(depth.reading().valid);
        EXPECT_NE(depth.reading().invalid_reason.find(reason), std::string::npos) << depth.reading().invalid_reason;
        EXPECT_DOUBLE_EQ(depth.reading().depth_m, good);  // the number is not replaced by garbage
    }
    EXPECT_EQ(depth.errors(), 5u);
    depth.on_read(pressure(111'000), t += 50ms);
    EXPECT_TRUE(depth.reading().valid);
}

Raw<ImuValue> imu(double heading, double roll = 0, double pitch = 0, double rate_z = 0) {
    ImuValue v;
    v.heading_deg = heading;
    v.roll_deg = roll;
    v.pitch_deg = pitch;
    v.rate_dps[2] = rate_z;
    v.calibration_system = 3;
    return {v, {}};
}

TEST(Attitude, HeadingOffsetWrapsAndYawRateIsClockwise) {
    AttitudeParams p;
    p.heading_offset_deg = 30;
    AttitudeEstimate attitude(p);
    attitude.on_read(imu(350, 5, -10, -45), TimePoint{0});
    const auto& r = attitude.reading();
    ASSERT_TRUE(r.valid);
    EXPECT_NEAR(r.heading_rad, 20 * std::numbers::pi / 180, 1e-12);
    EXPECT_NEAR(r.roll_rad, 5 * std::numbers::pi / 180, 1e-12);
    EXPECT_NEAR(r.pitch_rad, -10 * std::numbers::pi / 180, 1e-12);
    // Gyro z up, anticlockwise positive: -45 deg/s about it is turning clockwise.
    EXPECT_NEAR(r.yaw_rate_radps, 45 * std::numbers::pi / 180, 1e-12);
    EXPECT_EQ(r.calibration_system, 3);
}

TEST(Attitude, NaNOrOutOfRangeIsInvalid) {
    AttitudeEstimate attitude({});
    attitude.on_read(imu(10), TimePoint{0});
    ASSERT_TRUE(attitude.reading().valid);
    attitude.on_read(imu(std::nan("")), TimePoint{0});
    EXPECT_FALSE(attitude.reading().valid);
    attitude.on_read(imu(400), TimePoint{0});
    EXPECT_FALSE(attitude.reading().valid);
    EXPECT_NE(attitude.reading().invalid_reason.find("out of range"), std::string::npos);
    attitude.on_read({std::nullopt, "BNO055 at 0x28: fusion is not running"}, TimePoint{0});
    EXPECT_EQ(attitude.reading().invalid_reason, "BNO055 at 0x28: fusion is not running");
    EXPECT_EQ(attitude.errors(), 3u);
}

TEST(NavigationConfig, DepthAndAttitudeSectionsAreReadAndChecked) {
    const auto root = ConfigSection::from_string(
        "depth: {water_density_kgpm3: 1029, surface_pressure_pa: 101000}\n"
        "attitude: {heading_offset_deg: -12.5, yaw_rate_sign: '+'}\n");
    const auto d = load_depth_params(root.section("depth"));
    EXPECT_DOUBLE_EQ(d.water_density_kgpm3, 1029);
    EXPECT_EQ(d.surface_pressure_pa, 101000);
    const auto a = load_attitude_params(root.section("attitude"));
    EXPECT_DOUBLE_EQ(a.heading_offset_deg, -12.5);
    EXPECT_DOUBLE_EQ(a.yaw_rate_sign, 1.0);
    EXPECT_THROW(load_depth_params(ConfigSection::from_string("{water_density_kgpm3: 2000}")), std::exception);
}

}  // namespace
}  // namespace tritonz::sensing

namespace tritonz::sensing {
namespace {

TEST(NavigationBackend, TheSimBackendReadsTheLatestSampleAndGoesStale) {
    FakeClock clock;
    SimNavigationBackend sim(clock, std::chrono::milliseconds(500));
    EXPECT_FALSE(sim.read_pressure().value);
    sim.feed({105'000, 14.0, 90.0, 1.0, -2.0, 30.0});
    const auto p = sim.read_pressure();
    ASSERT_TRUE(p.value);
    EXPECT_DOUBLE_EQ(p.value->pressure_pa, 105'000);
    EXPECT_DOUBLE_EQ(p.value->temperature_c, 14.0);
    // Read as a BNO055 at its default placement reads it: the clockwise rate on -z.
    AttitudeEstimate attitude({});
    attitude.on_read(sim.read_imu(), clock.now());
    EXPECT_NEAR(attitude.reading().yaw_rate_radps, 30.0 * std::numbers::pi / 180, 1e-12);
    EXPECT_NEAR(attitude.reading().heading_rad, std::numbers::pi / 2, 1e-12);
    clock.advance(std::chrono::milliseconds(600));
    const auto stale = sim.read_imu();
    EXPECT_FALSE(stale.value);
    EXPECT_NE(stale.error.find("no sim/navigation sample"), std::string::npos) << stale.error;
}

TEST(NavigationBackend, TheChipsReadingsAndFailuresReachTheLogicAsRawReads) {
    FakeClock clock;
    hardware::FakeMs5837Bus bus(clock);
    bus.prom = {0x9340, 34982, 36352, 20328, 22354, 26646, 26146};  // the datasheet's example
    bus.d1 = 4958179;
    bus.d2 = 6815414;
    hardware::Ms5837 chip(bus, clock, hardware::Ms5837::Osr::R4096);
    chip.start();
    const auto r = read_pressure_chip(chip);
    ASSERT_TRUE(r.value);
    EXPECT_DOUBLE_EQ(r.value->pressure_pa, 399'980);
    bus.present = false;
    const auto failed = read_pressure_chip(chip);
    EXPECT_FALSE(failed.value);
    EXPECT_NE(failed.error.find("no device answers at 0x76"), std::string::npos) << failed.error;
}

TEST(NavigationBackend, ConfigFollowsTheSensingBackendAndChecksTheChipsSettings) {
    const auto empty = ConfigSection::from_string("{}");
    EXPECT_EQ(load_navigation_config(empty, "sim").backend, "sim");
    EXPECT_EQ(load_navigation_config(empty, "linux").backend, "linux");
    EXPECT_EQ(load_navigation_config(empty, "mcu").backend, "none");  // the I/O board has neither chip
    const auto c = load_navigation_config(
        ConfigSection::from_string("navigation: {backend: linux, pressure: {osr: 1024}, imu: {placement: 6, mode: imu}}"),
        "sim");
    EXPECT_EQ(c.pressure_osr, hardware::Ms5837::Osr::R1024);
    EXPECT_EQ(c.imu.axis_map_config, 0x21);
    EXPECT_EQ(c.imu.axis_map_sign, 0x07);
    EXPECT_EQ(c.imu.mode, hardware::Bno055::Mode::Imu);
    EXPECT_THROW(load_navigation_config(ConfigSection::from_string("navigation: {pressure: {osr: 1000}}"), "sim"),
                 ConfigError);
    EXPECT_EQ(make_navigation_backend(load_navigation_config(empty, "mcu"), FakeClock()), nullptr);
}

}  // namespace
}  // namespace tritonz::sensing
