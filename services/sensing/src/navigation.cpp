#include "tritonz/sensing/navigation.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace tritonz::sensing {

namespace {
constexpr double kDegree = std::numbers::pi / 180.0;

bool finite_all(std::initializer_list<double> values) {
    for (const double v : values) {
        if (!std::isfinite(v)) {
            return false;
        }
    }
    return true;
}
}  // namespace

DepthParams load_depth_params(const ConfigSection& s) {
    DepthParams p;
    p.water_density_kgpm3 = s.number("water_density_kgpm3", p.water_density_kgpm3, 990.0, 1050.0);
    p.surface_samples = static_cast<int>(s.integer("surface_samples", p.surface_samples, 1, 1000));
    if (s.has("surface_pressure_pa")) {
        p.surface_pressure_pa = s.required_number("surface_pressure_pa", 50'000.0, 120'000.0);
    }
    p.max_pressure_pa = s.number("max_pressure_pa", p.max_pressure_pa, 120'000.0, 3'000'000.0);
    return p;
}

DepthEstimate::DepthEstimate(DepthParams p) : params_(std::move(p)) {
    surface_pa_ = params_.surface_pressure_pa;
}

std::string DepthEstimate::on_read(const Raw<PressureValue>& r, TimePoint now) {
    const auto invalid = [&](const std::string& why) {
        reading_.valid = false;
        reading_.invalid_reason = why;
        return log_.on_error("pressure sensor", why, now);
    };
    if (!r.value) {
        return invalid(r.error);
    }
    const auto& v = *r.value;
    if (!finite_all({v.pressure_pa, v.temperature_c})) {
        return invalid("reads NaN or infinity");
    }
    if (v.pressure_pa <= 0 || v.pressure_pa > params_.max_pressure_pa) {
        return invalid(fmt::format("pressure {:.0f} Pa is outside (0, {:.0f}]", v.pressure_pa, params_.max_pressure_pa));
    }
    if (v.temperature_c < params_.min_temperature_c || v.temperature_c > params_.max_temperature_c) {
        return invalid(fmt::format("water temperature {:.1f} degC is outside [{:.0f}, {:.0f}]", v.temperature_c,
                                   params_.min_temperature_c, params_.max_temperature_c));
    }
    std::string line;
    if (!surface_pa_) {
        surface_samples_.push_back(v.pressure_pa);
        if (static_cast<int>(surface_samples_.size()) < params_.surface_samples) {
            reading_.valid = false;
            reading_.invalid_reason = "taking the surface pressure";
            return {};
        }
        double sum = 0;
        for (const double x : surface_samples_) {
            sum += x;
        }
        const double mean = sum / static_cast<double>(surface_samples_.size());
        if (mean < params_.surface_min_pa || mean > params_.surface_max_pa) {
            surface_pa_ = kStandardAtmospherePa;
            line = fmt::format("pressure at start {:.0f} Pa is no surface pressure (started underwater?): depth is taken "
                               "from {:.0f} Pa; set depth.surface_pressure_pa to fix it",
                               mean, kStandardAtmospherePa);
        } else {
            surface_pa_ = mean;
            line = fmt::format("surface pressure {:.0f} Pa (mean of {} samples)", mean, surface_samples_.size());
        }
    }
    reading_.valid = true;
    reading_.invalid_reason.clear();
    reading_.pressure_pa = v.pressure_pa;
    reading_.water_temperature_c = v.temperature_c;
    reading_.depth_m = (v.pressure_pa - *surface_pa_) / (params_.water_density_kgpm3 * kGravity);
    return line;
}

AttitudeParams load_attitude_params(const ConfigSection& s) {
    AttitudeParams p;
    p.heading_offset_deg = s.number("heading_offset_deg", p.heading_offset_deg, -360.0, 360.0);
    p.yaw_rate_axis = static_cast<int>(s.integer("yaw_rate_axis", p.yaw_rate_axis, 0, 2));
    p.yaw_rate_sign = s.choice("yaw_rate_sign", p.yaw_rate_sign < 0 ? "-" : "+", {"+", "-"}) == "-" ? -1.0 : 1.0;
    return p;
}

std::string AttitudeEstimate::on_read(const Raw<ImuValue>& r, TimePoint now) {
    const auto invalid = [&](const std::string& why) {
        reading_.valid = false;
        reading_.invalid_reason = why;
        return log_.on_error("IMU", why, now);
    };
    if (!r.value) {
        return invalid(r.error);
    }
    const auto& v = *r.value;
    if (!finite_all({v.heading_deg, v.roll_deg, v.pitch_deg, v.rate_dps[0], v.rate_dps[1], v.rate_dps[2]})) {
        return invalid("reads NaN or infinity");
    }
    // The BNO055's ranges (Windows orientation): heading [0, 360], roll [-90, 90], pitch [-180, 180].
    if (v.heading_deg < 0 || v.heading_deg > 360 || std::abs(v.roll_deg) > 180 || std::abs(v.pitch_deg) > 180) {
        return invalid(fmt::format("heading {:.1f}, roll {:.1f}, pitch {:.1f} degrees are out of range", v.heading_deg,
                                   v.roll_deg, v.pitch_deg));
    }
    const double rate = v.rate_dps[params_.yaw_rate_axis] * params_.yaw_rate_sign;
    if (std::abs(rate) > 2000) {
        return invalid(fmt::format("yaw rate {:.0f} deg/s is beyond the gyro's range", rate));
    }
    double heading = std::fmod(v.heading_deg + params_.heading_offset_deg, 360.0);
    if (heading < 0) {
        heading += 360.0;
    }
    reading_.valid = true;
    reading_.invalid_reason.clear();
    reading_.heading_rad = heading * kDegree;
    reading_.roll_rad = v.roll_deg * kDegree;
    reading_.pitch_rad = v.pitch_deg * kDegree;
    reading_.yaw_rate_radps = rate * kDegree;
    reading_.calibration_system = v.calibration_system;
    reading_.calibration_gyro = v.calibration_gyro;
    reading_.calibration_accel = v.calibration_accel;
    reading_.calibration_mag = v.calibration_mag;
    return {};
}

}  // namespace tritonz::sensing
