#pragma once
// Where sensing's readings come from, chosen in config:
//   linux  the DHT11 and the leak probe on GPIO lines (libgpiod), the battery through an
//          ADS1115 on i2c-dev (a divider on one input, a current shunt across two others)
//   sim    the simulator's sim/sensors topic (the node feeds it each sample)
//   mcu    the I/O board's Sensors frames on its serial port (gateway/PROTOCOL.md), read on a
//          thread of its own; the port is reopened when the board comes back
// A missing GPIO chip or I2C bus throws hardware::HardwareError at construction, naming it.

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <optional>
#include <string>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/common/serial_protocol.hpp"
#include "tritonz/hardware/ads1115.hpp"
#include "tritonz/hardware/framed_port.hpp"
#include "tritonz/hardware/gpio.hpp"
#include "tritonz/hardware/i2c_bus.hpp"
#include "tritonz/sensing/fresh_sample.hpp"
#include "tritonz/sensing/monitors.hpp"

namespace tritonz::sensing {

class SensorBackend {
public:
    virtual ~SensorBackend() = default;
    virtual Raw<EnvironmentValue> read_environment() = 0;
    virtual Raw<BatteryValue> read_battery() = 0;
    virtual Raw<bool> read_leak_probe() = 0;
    virtual std::string name() const = 0;
};

struct AdcConfig {
    std::uint8_t address = 0x48;
    double divider_ratio = 11.0;    // battery volts per volt at the ADC input
    double shunt_ohm = 0.001;       // across the differential input
    double amplifier_gain = 50.0;   // of the current-sense amplifier before the ADC (1: none)
};

// The battery reading from an ADS1115 on any bus (tests give it a fake one).
Raw<BatteryValue> read_battery_adc(hardware::Ads1115& adc, const AdcConfig& c);

struct LinuxSensorConfig {
    std::string gpio_chip = "gpiochip0";
    unsigned dht11_line = 4;
    unsigned leak_line = 17;
    bool leak_active_low = true;  // the probe pulls the line low when wet
    std::string i2c_device = "/dev/i2c-1";
    AdcConfig adc;
};

class LinuxSensorBackend final : public SensorBackend {
public:
    explicit LinuxSensorBackend(const LinuxSensorConfig& c);
    Raw<EnvironmentValue> read_environment() override;
    Raw<BatteryValue> read_battery() override;
    Raw<bool> read_leak_probe() override;
    std::string name() const override { return "linux"; }

private:
    LinuxSensorConfig config_;
    hardware::GpioChip chip_;
    hardware::Dht11Line dht11_;
    hardware::GpioInput leak_;
    hardware::LinuxI2cBus bus_;
    hardware::Ads1115 adc_;
};

class SimSensorBackend final : public SensorBackend {
public:
    struct Sample {
        double battery_v, battery_current_a, hull_temperature_c, hull_humidity_pct;
        bool leak_probe_wet;
    };
    // `clock`: the node's, which stamps each sample as it arrives and judges its age.
    explicit SimSensorBackend(const Clock& clock, Duration stale_after = std::chrono::seconds(1))
        : latest_(clock, stale_after) {}
    void feed(const Sample& s) { latest_.feed(s); }
    Raw<EnvironmentValue> read_environment() override;
    Raw<BatteryValue> read_battery() override;
    Raw<bool> read_leak_probe() override;
    std::string name() const override { return "sim"; }

private:
    FreshSample<Sample> latest_;
};

struct McuSensorConfig {
    std::string device = "/dev/ttyACM0";
    int baud = 115200;
    Duration stale_after = std::chrono::seconds(3);
};

class McuSensorBackend final : public SensorBackend {
public:
    McuSensorBackend(const McuSensorConfig& c, const Clock& clock);
    ~McuSensorBackend() override;
    Raw<EnvironmentValue> read_environment() override;
    Raw<BatteryValue> read_battery() override;
    Raw<bool> read_leak_probe() override;
    std::string name() const override { return "mcu"; }

private:
    void loop();
    // The latest Sensors frame if it is fresh, else the reason it is not.
    std::optional<serial::SensorsMsg> fresh(std::string& why) const;
    McuSensorConfig config_;
    const Clock& clock_;
    hardware::FramedPort port_;
    mutable std::mutex mutex_;
    std::optional<serial::SensorsMsg> last_;
    TimePoint last_at_{0};
    std::string port_problem_;
    std::atomic<bool> stop_{false};
    std::thread thread_;  // last: started when everything it uses exists
};

struct BackendConfig {
    std::string backend = "sim";
    LinuxSensorConfig hw;  // the linux backend's devices
    McuSensorConfig mcu;
};
BackendConfig load_backend_config(const ConfigSection& root);
std::unique_ptr<SensorBackend> make_backend(const BackendConfig& c, const Clock& clock);

}  // namespace tritonz::sensing
