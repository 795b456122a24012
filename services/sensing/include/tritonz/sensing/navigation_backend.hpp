#pragma once
// Where depth and attitude readings come from, chosen in config (`navigation.backend`):
//   linux  an MS5837-30BA and a BNO055 on i2c-dev, each on its own descriptor (the two are read
//          from two threads, and i2c-dev keeps one selected address per descriptor)
//   sim    the simulator's sim/navigation topic (the node feeds it each sample)
//   none   neither sensor: sensing/depth and sensing/attitude are not published
// A missing bus or chip throws hardware::HardwareError at construction, naming it.

#include <memory>
#include <optional>
#include <string>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/hardware/bno055.hpp"
#include "tritonz/hardware/i2c_bus.hpp"
#include "tritonz/hardware/ms5837.hpp"
#include "tritonz/sensing/fresh_sample.hpp"
#include "tritonz/sensing/navigation.hpp"

namespace tritonz::sensing {

class NavigationBackend {
public:
    virtual ~NavigationBackend() = default;
    virtual Raw<PressureValue> read_pressure() = 0;
    virtual Raw<ImuValue> read_imu() = 0;
    virtual std::string name() const = 0;
};

struct NavigationConfig {
    std::string backend = "sim";
    std::string i2c_device = "/dev/i2c-1";
    hardware::Ms5837::Osr pressure_osr = hardware::Ms5837::Osr::R4096;
    std::uint8_t imu_address = hardware::Bno055::kAddressComLow;
    hardware::Bno055::Setup imu;
    Duration sim_stale_after = std::chrono::milliseconds(500);
};
// The `navigation` section; `sensing_backend` (the top-level `backend`) is its default: sim and
// linux alike, none beside an I/O board (it carries neither sensor).
NavigationConfig load_navigation_config(const ConfigSection& root, const std::string& sensing_backend);

// The chips' readings as sensing's logic takes them, on any bus (tests give fakes).
Raw<PressureValue> read_pressure_chip(hardware::Ms5837& chip);
Raw<ImuValue> read_imu_chip(hardware::Bno055& chip);

class LinuxNavigationBackend final : public NavigationBackend {
public:
    explicit LinuxNavigationBackend(const NavigationConfig& c);
    Raw<PressureValue> read_pressure() override { return read_pressure_chip(pressure_); }
    Raw<ImuValue> read_imu() override;
    std::string name() const override { return "linux"; }

private:
    SteadyClock clock_;
    hardware::LinuxI2cBus pressure_bus_;
    hardware::LinuxI2cBus imu_bus_;
    hardware::Ms5837 pressure_;
    hardware::Bno055 imu_;
    int imu_failures_in_row_ = 0;
};

class SimNavigationBackend final : public NavigationBackend {
public:
    struct Sample {
        double pressure_pa, water_temperature_c, heading_deg, roll_deg, pitch_deg, yaw_rate_dps;
    };
    SimNavigationBackend(const Clock& clock, Duration stale_after) : latest_(clock, stale_after) {}
    void feed(const Sample& s) { latest_.feed(s); }
    Raw<PressureValue> read_pressure() override;
    Raw<ImuValue> read_imu() override;
    std::string name() const override { return "sim"; }

private:
    FreshSample<Sample> latest_;
};

// Empty for backend none.
std::unique_ptr<NavigationBackend> make_navigation_backend(const NavigationConfig& c, const Clock& clock);

}  // namespace tritonz::sensing
