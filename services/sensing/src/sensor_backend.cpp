#include "tritonz/sensing/sensor_backend.hpp"

#include <fmt/format.h>

#include "tritonz/hardware/hardware_error.hpp"
#include "tritonz/sensing/dht11.hpp"

namespace tritonz::sensing {

Raw<BatteryValue> read_battery_adc(hardware::Ads1115& adc, const AdcConfig& c) {
    try {
        const auto v = adc.read(hardware::Ads1115::Input::Ain0, 4.096);
        const auto i = adc.read(hardware::Ads1115::Input::Diff23, 0.256);
        if (v.at_rail || i.at_rail) {
            return {std::nullopt, fmt::format("ADC input at a rail ({} {}): divider or shunt disconnected?",
                                              v.at_rail ? "voltage" : "current", v.at_rail ? v.raw : i.raw)};
        }
        return {BatteryValue{v.volts * c.divider_ratio, i.volts / c.amplifier_gain / c.shunt_ohm}, {}};
    } catch (const hardware::HardwareError& e) {
        return {std::nullopt, e.what()};
    }
}

LinuxSensorBackend::LinuxSensorBackend(const LinuxSensorConfig& c)
    : config_(c),
      chip_(c.gpio_chip),
      dht11_(chip_, c.dht11_line, "tritonz-sensing"),
      leak_(chip_, c.leak_line, c.leak_active_low, "tritonz-sensing"),
      bus_(c.i2c_device),
      adc_(bus_, c.adc.address) {}

Raw<EnvironmentValue> LinuxSensorBackend::read_environment() {
    try {
        const auto r = decode_dht11(dht11_.exchange());
        if (!r.ok()) {
            return {std::nullopt, r.detail};
        }
        return {EnvironmentValue{r.temperature_c, r.humidity_pct}, {}};
    } catch (const hardware::HardwareError& e) {
        return {std::nullopt, e.what()};
    }
}

Raw<BatteryValue> LinuxSensorBackend::read_battery() { return read_battery_adc(adc_, config_.adc); }

Raw<bool> LinuxSensorBackend::read_leak_probe() {
    try {
        return {leak_.read(), {}};
    } catch (const hardware::HardwareError& e) {
        return {std::nullopt, e.what()};
    }
}

void SimSensorBackend::feed(const Sample& s, TimePoint now) {
    std::lock_guard lock(mutex_);
    last_ = s;
    last_at_ = now;
}

void SimSensorBackend::set_now(TimePoint now) {
    std::lock_guard lock(mutex_);
    now_ = now;
}

std::optional<SimSensorBackend::Sample> SimSensorBackend::fresh() const {
    std::lock_guard lock(mutex_);
    if (!last_ || now_ - last_at_ > stale_after_) {
        return std::nullopt;
    }
    return last_;
}

Raw<EnvironmentValue> SimSensorBackend::read_environment() {
    const auto s = fresh();
    if (!s) {
        return {std::nullopt, "no sim/sensors sample within the last second (is tritonz-sim running?)"};
    }
    return {EnvironmentValue{s->hull_temperature_c, s->hull_humidity_pct}, {}};
}

Raw<BatteryValue> SimSensorBackend::read_battery() {
    const auto s = fresh();
    if (!s) {
        return {std::nullopt, "no sim/sensors sample within the last second"};
    }
    return {BatteryValue{s->battery_v, s->battery_current_a}, {}};
}

Raw<bool> SimSensorBackend::read_leak_probe() {
    const auto s = fresh();
    if (!s) {
        return {std::nullopt, "no sim/sensors sample within the last second"};
    }
    return {s->leak_probe_wet, {}};
}

BackendConfig load_backend_config(const ConfigSection& root) {
    BackendConfig c;
    c.backend = root.choice("backend", c.backend, {"sim", "linux"});
    auto& l = c.hw;
    const auto gpio = root.section("gpio");
    l.gpio_chip = gpio.text("chip", l.gpio_chip);
    l.dht11_line = static_cast<unsigned>(gpio.integer("dht11_line", l.dht11_line, 0, 511));
    l.leak_line = static_cast<unsigned>(gpio.integer("leak_line", l.leak_line, 0, 511));
    l.leak_active_low = gpio.boolean("leak_active_low", l.leak_active_low);
    if (l.dht11_line == l.leak_line) {
        gpio.fail("leak_line", "the DHT11 and the leak probe need lines of their own");
    }
    const auto adc = root.section("adc");
    l.i2c_device = adc.text("device", l.i2c_device);
    l.adc.address = static_cast<std::uint8_t>(adc.integer("address", l.adc.address, 0x48, 0x4B));
    l.adc.divider_ratio = adc.number("divider_ratio", l.adc.divider_ratio, 1.0, 100.0);
    l.adc.shunt_ohm = adc.number("shunt_ohm", l.adc.shunt_ohm, 1e-5, 10.0);
    l.adc.amplifier_gain = adc.number("amplifier_gain", l.adc.amplifier_gain, 1.0, 1000.0);
    return c;
}

std::unique_ptr<SensorBackend> make_backend(const BackendConfig& c) {
    if (c.backend == "linux") {
        return std::make_unique<LinuxSensorBackend>(c.hw);
    }
    return std::make_unique<SimSensorBackend>();
}

}  // namespace tritonz::sensing
