#pragma once
// What sensing makes of the pressure sensor and the IMU, free of DDS and hardware: depth from
// pressure (the water's density, a surface pressure taken at start), heading, roll and pitch in
// the vehicle's frame (a heading offset for the mounting), each reading checked and marked
// invalid with a reason, never passed on as a number it cannot be. Time comes from the caller.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/sensing/monitors.hpp"

namespace tritonz::sensing {

struct PressureValue {
    double pressure_pa = 0;
    double temperature_c = 0;
};

struct DepthParams {
    double water_density_kgpm3 = 997.0;  // fresh; sea water 1029
    // Samples averaged for the surface pressure when the service starts. A pressure then outside
    // [min, max] means it started underwater (or the sensor is wrong): the standard atmosphere
    // is used instead, and said so.
    int surface_samples = 10;
    double surface_min_pa = 80'000, surface_max_pa = 105'000;  // 105 kPa: 0.4 m under a high
    std::optional<double> surface_pressure_pa;  // fixed in config: no sampling at start
    // The 30BA's range, and the water the vehicle can be in.
    double max_pressure_pa = 3'000'000;
    double min_temperature_c = -5, max_temperature_c = 45;
};
DepthParams load_depth_params(const ConfigSection& section);

struct DepthReading {
    bool valid = false;
    std::string invalid_reason;  // when not valid
    double depth_m = 0;          // positive down, from the surface pressure
    double pressure_pa = 0;
    double water_temperature_c = 0;
};

class DepthEstimate {
public:
    static constexpr double kStandardAtmospherePa = 101'325;
    static constexpr double kGravity = 9.80665;

    explicit DepthEstimate(DepthParams p);
    // One read of the sensor. Returns a log line when one is due (bounded rate), else empty.
    std::string on_read(const Raw<PressureValue>& r, TimePoint now);
    const DepthReading& reading() const { return reading_; }
    std::optional<double> surface_pressure_pa() const { return surface_pa_; }
    std::uint32_t errors() const { return log_.count(); }

private:
    DepthParams params_;
    std::optional<double> surface_pa_;
    std::vector<double> surface_samples_;
    DepthReading reading_;
    ErrorLog log_;
};

struct AttitudeParams {
    double heading_offset_deg = 0;  // added to the IMU's heading: its mounting, or magnetic declination
    // The IMU's rotation rate axis and sign that is the vehicle's yaw rate, clockwise positive
    // (with the BNO055's default mounting its z axis points up: -z).
    int yaw_rate_axis = 2;
    double yaw_rate_sign = -1;
};
AttitudeParams load_attitude_params(const ConfigSection& section);

struct ImuValue {
    double heading_deg = 0, roll_deg = 0, pitch_deg = 0;
    double rate_dps[3] = {0, 0, 0};
    int calibration_system = 0, calibration_gyro = 0, calibration_accel = 0, calibration_mag = 0;
};

struct AttitudeReading {
    bool valid = false;
    std::string invalid_reason;
    double heading_rad = 0;  // [0, 2 pi), clockwise from north
    double roll_rad = 0;     // starboard down positive
    double pitch_rad = 0;    // nose up positive
    double yaw_rate_radps = 0;
    int calibration_system = 0, calibration_gyro = 0, calibration_accel = 0, calibration_mag = 0;
};

class AttitudeEstimate {
public:
    explicit AttitudeEstimate(AttitudeParams p) : params_(p) {}
    std::string on_read(const Raw<ImuValue>& r, TimePoint now);
    const AttitudeReading& reading() const { return reading_; }
    std::uint32_t errors() const { return log_.count(); }

private:
    AttitudeParams params_;
    AttitudeReading reading_;
    ErrorLog log_;
};

}  // namespace tritonz::sensing
