#include "tritonz/sensing/sensor_backend.hpp"

#include <spdlog/spdlog.h>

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

Raw<EnvironmentValue> SimSensorBackend::read_environment() {
    const auto s = latest_.fresh();
    if (!s) {
        return {std::nullopt, "no sim/sensors sample within the last second (is tritonz-sim running?)"};
    }
    return {EnvironmentValue{s->hull_temperature_c, s->hull_humidity_pct}, {}};
}

Raw<BatteryValue> SimSensorBackend::read_battery() {
    const auto s = latest_.fresh();
    if (!s) {
        return {std::nullopt, "no sim/sensors sample within the last second"};
    }
    return {BatteryValue{s->battery_v, s->battery_current_a}, {}};
}

Raw<bool> SimSensorBackend::read_leak_probe() {
    const auto s = latest_.fresh();
    if (!s) {
        return {std::nullopt, "no sim/sensors sample within the last second"};
    }
    return {s->leak_probe_wet, {}};
}

McuSensorBackend::McuSensorBackend(const McuSensorConfig& c, const Clock& clock)
    : config_(c), clock_(clock), port_(c.device, c.baud), thread_([this] { loop(); }) {}

McuSensorBackend::~McuSensorBackend() {
    stop_ = true;
    thread_.join();
}

void McuSensorBackend::loop() {
    TimePoint next_heartbeat{0};
    std::optional<TimePoint> board_heard;
    bool board_silent = false;
    const auto on_frame = [&](const serial::Frame& f) {
        if (serial::parse_as<serial::HeartbeatMsg>(f)) {
            board_heard = clock_.now();
            if (board_silent) {
                spdlog::info("I/O board heartbeat back on {}", config_.device);
                board_silent = false;
            }
            return;
        }
        if (const auto m = serial::parse_as<serial::SensorsMsg>(f)) {
            std::lock_guard lock(mutex_);
            last_ = m;
            last_at_ = clock_.now();
        }
    };
    const auto on_event = [this](hardware::FramedPort::Event e, const std::string& detail) {
        std::lock_guard lock(mutex_);
        port_problem_ = e == hardware::FramedPort::Event::Lost ? detail : "";
    };
    while (!stop_) {
        port_.poll(std::chrono::milliseconds(50), on_frame, on_event);
        const TimePoint now = clock_.now();
        // The board beats at 10 Hz: a second without one is a hung or unplugged board, said once.
        if (board_heard && !board_silent && now - *board_heard > std::chrono::seconds(1)) {
            spdlog::warn("I/O board on {} silent for 1 s (no heartbeat); its readings go invalid after {:.0f} s",
                         config_.device, to_seconds(config_.stale_after));
            board_silent = true;
        }
        if (port_.is_open() && now >= next_heartbeat) {
            port_.send(static_cast<std::uint8_t>(serial::MessageType::Heartbeat),
                       serial::HeartbeatMsg{static_cast<std::uint32_t>(now.count() / 1000000), 0}.payload());
            next_heartbeat = now + std::chrono::milliseconds(500);
        }
    }
}

std::optional<serial::SensorsMsg> McuSensorBackend::fresh(std::string& why) const {
    std::lock_guard lock(mutex_);
    if (!port_problem_.empty()) {
        why = "I/O board unavailable: " + port_problem_;
        return std::nullopt;
    }
    if (!last_ || clock_.now() - last_at_ > config_.stale_after) {
        why = "no Sensors frame from the I/O board on " + config_.device + " within " +
              std::to_string(static_cast<int>(to_seconds(config_.stale_after))) + " s";
        return std::nullopt;
    }
    return last_;
}

namespace {
// A reading from the latest frame: missing when the frame is, invalid when the board says so.
template <class T, class Make>
Raw<T> board_reading(const std::optional<serial::SensorsMsg>& m, const std::string& why, std::uint8_t valid_bit,
                     const char* invalid, Make make) {
    if (!m) {
        return {std::nullopt, why};
    }
    if ((m->valid & valid_bit) == 0) {
        return {std::nullopt, invalid};
    }
    return {make(*m), {}};
}
}  // namespace

Raw<EnvironmentValue> McuSensorBackend::read_environment() {
    std::string why;
    const auto m = fresh(why);
    return board_reading<EnvironmentValue>(m, why, 1, "the I/O board's DHT11 read failed", [](const serial::SensorsMsg& s) {
        return EnvironmentValue{s.temperature_dc / 10.0, s.humidity_dpct / 10.0};
    });
}

Raw<BatteryValue> McuSensorBackend::read_battery() {
    std::string why;
    const auto m = fresh(why);
    return board_reading<BatteryValue>(m, why, 2, "the I/O board's battery reading is not valid", [](const serial::SensorsMsg& s) {
        return BatteryValue{s.battery_mv / 1000.0, s.current_ma / 1000.0};
    });
}

Raw<bool> McuSensorBackend::read_leak_probe() {
    std::string why;
    const auto m = fresh(why);
    return board_reading<bool>(m, why, 4, "the I/O board could not read the leak probe",
                               [](const serial::SensorsMsg& s) { return s.leak_wet != 0; });
}

BackendConfig load_backend_config(const ConfigSection& root) {
    BackendConfig c;
    c.backend = root.choice("backend", c.backend, {"sim", "linux", "mcu"});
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
    const auto mcu = root.section("mcu");
    c.mcu.device = mcu.text("device", c.mcu.device);
    c.mcu.baud = static_cast<int>(mcu.integer("baud", c.mcu.baud, 9600, 921600));
    c.mcu.stale_after = from_seconds(mcu.number("stale_after_s", to_seconds(c.mcu.stale_after), 1.5, 30.0));
    return c;
}

std::unique_ptr<SensorBackend> make_backend(const BackendConfig& c, const Clock& clock) {
    if (c.backend == "linux") {
        return std::make_unique<LinuxSensorBackend>(c.hw);
    }
    if (c.backend == "mcu") {
        return std::make_unique<McuSensorBackend>(c.mcu, clock);
    }
    return std::make_unique<SimSensorBackend>(clock);
}

}  // namespace tritonz::sensing
