#include "tritonz/sensing/navigation_backend.hpp"

#include <fmt/format.h>

#include "tritonz/hardware/hardware_error.hpp"

namespace tritonz::sensing {

NavigationConfig load_navigation_config(const ConfigSection& root, const std::string& sensing_backend) {
    NavigationConfig c;
    const auto s = root.section("navigation");
    c.backend = s.choice("backend", sensing_backend == "mcu" ? "none" : sensing_backend, {"sim", "linux", "none"});
    c.i2c_device = s.text("i2c_device", c.i2c_device);
    const auto pressure = s.section("pressure");
    try {
        c.pressure_osr = hardware::Ms5837::osr_from(static_cast<int>(pressure.integer("osr", 4096, 256, 8192)));
    } catch (const std::invalid_argument& e) {
        pressure.fail("osr", e.what());
    }
    const auto imu = s.section("imu");
    c.imu_address = static_cast<std::uint8_t>(imu.integer("address", c.imu_address, 0x28, 0x29));
    c.imu.mode = imu.choice("mode", "ndof", {"ndof", "imu"}) == "imu" ? hardware::Bno055::Mode::Imu
                                                                     : hardware::Bno055::Mode::Ndof;
    std::tie(c.imu.axis_map_config, c.imu.axis_map_sign) =
        hardware::Bno055::placement(static_cast<int>(imu.integer("placement", 1, 0, 7)));
    c.sim_stale_after = from_seconds(s.number("sim_stale_after_s", to_seconds(c.sim_stale_after), 0.05, 5.0));
    return c;
}

Raw<PressureValue> read_pressure_chip(hardware::Ms5837& chip) {
    try {
        const auto r = chip.read();
        return {PressureValue{r.pressure_pa, r.temperature_c}, {}};
    } catch (const hardware::HardwareError& e) {
        return {std::nullopt, e.what()};
    }
}

Raw<ImuValue> read_imu_chip(hardware::Bno055& chip) {
    try {
        const auto r = chip.read();
        ImuValue v;
        v.heading_deg = r.heading_deg;
        v.roll_deg = r.roll_deg;
        v.pitch_deg = r.pitch_deg;
        for (std::size_t i = 0; i < 3; ++i) {
            v.rate_dps[i] = r.rate_dps[i];
        }
        v.calibration_system = r.calibration.system;
        v.calibration_gyro = r.calibration.gyro;
        v.calibration_accel = r.calibration.accel;
        v.calibration_mag = r.calibration.mag;
        return {v, {}};
    } catch (const hardware::HardwareError& e) {
        return {std::nullopt, e.what()};
    }
}

LinuxNavigationBackend::LinuxNavigationBackend(const NavigationConfig& c)
    : pressure_bus_(c.i2c_device),
      imu_bus_(c.i2c_device),
      pressure_(pressure_bus_, clock_, c.pressure_osr),
      imu_(imu_bus_, clock_, c.imu_address, c.imu) {
    pressure_.start();
    imu_.start();
}

Raw<ImuValue> LinuxNavigationBackend::read_imu() {
    auto r = read_imu_chip(imu_);
    imu_failures_in_row_ = r.value ? 0 : imu_failures_in_row_ + 1;
    // A chip that reset (brown-out) comes back in CONFIG mode: set it up again, which takes its
    // 650 ms boot. Not for one bus glitch: that costs one reading, a restart a heading hold.
    if (!imu_.started() || imu_failures_in_row_ >= 3) {
        try {
            imu_.start();
            imu_failures_in_row_ = 0;
        } catch (const hardware::HardwareError&) {
        }
    }
    return r;
}

Raw<PressureValue> SimNavigationBackend::read_pressure() {
    const auto s = latest_.fresh();
    if (!s) {
        return {std::nullopt, fmt::format("no sim/navigation sample within {} s (is tritonz-sim running?)",
                                          to_seconds(latest_.stale_after()))};
    }
    return {PressureValue{s->pressure_pa, s->water_temperature_c}, {}};
}

Raw<ImuValue> SimNavigationBackend::read_imu() {
    const auto s = latest_.fresh();
    if (!s) {
        return {std::nullopt, fmt::format("no sim/navigation sample within {} s", to_seconds(latest_.stale_after()))};
    }
    ImuValue v;
    v.heading_deg = s->heading_deg;
    v.roll_deg = s->roll_deg;
    v.pitch_deg = s->pitch_deg;
    // The simulator gives the yaw rate clockwise; a BNO055 mounted as placement P1 reads it on
    // its z axis, anticlockwise (AttitudeParams' default axis and sign).
    v.rate_dps[2] = -s->yaw_rate_dps;
    v.calibration_system = v.calibration_gyro = v.calibration_accel = v.calibration_mag = 3;
    return {v, {}};
}

std::unique_ptr<NavigationBackend> make_navigation_backend(const NavigationConfig& c, const Clock& clock) {
    if (c.backend == "linux") {
        return std::make_unique<LinuxNavigationBackend>(c);
    }
    if (c.backend == "sim") {
        return std::make_unique<SimNavigationBackend>(clock, c.sim_stale_after);
    }
    return nullptr;
}

}  // namespace tritonz::sensing
