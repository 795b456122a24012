#include "tritonz/propulsion/pwm_output.hpp"

#include "tritonz/propulsion/mcu_output.hpp"

namespace tritonz::propulsion {

namespace {
std::vector<int> channel_numbers(const std::vector<ThrusterChannel>& channels) {
    std::vector<int> out;
    for (const auto& c : channels) {
        out.push_back(c.channel);
    }
    return out;
}
}  // namespace

Pca9685Output::Pca9685Output(hardware::I2cBus& bus, std::uint8_t address, std::vector<ThrusterChannel> channels,
                             double frequency_hz, std::uint16_t neutral_us)
    : chip_(bus, address, frequency_hz),
      channels_(std::move(channels)),
      fatal_neutral_(bus, chip_, channel_numbers(channels_), neutral_us) {
    write(std::vector<std::uint16_t>(channels_.size(), neutral_us));
}

void Pca9685Output::write(const std::vector<std::uint16_t>& pulse_us) {
    for (std::size_t i = 0; i < channels_.size() && i < pulse_us.size(); ++i) {
        chip_.set_pulse_us(channels_[i].channel, pulse_us[i]);
    }
}

SysfsPwmOutput::SysfsPwmOutput(std::string chip, std::vector<ThrusterChannel> channels, std::uint16_t neutral_us,
                               double frequency_hz)
    : channels_(std::move(channels)),
      chip_(std::move(chip), channel_numbers(channels_), neutral_us, frequency_hz),
      fatal_neutral_(chip_, channel_numbers(channels_), neutral_us) {}

void SysfsPwmOutput::write(const std::vector<std::uint16_t>& pulse_us) {
    for (std::size_t i = 0; i < channels_.size() && i < pulse_us.size(); ++i) {
        chip_.set_pulse_us(channels_[i].channel, pulse_us[i]);
    }
}

// ---- selection ----

OutputConfig load_output_config(const ConfigSection& root) {
    OutputConfig c;
    c.backend = root.choice("backend", "sim", {"sim", "pca9685", "sysfs-pwm", "mcu"});
    const auto pca = root.section("pca9685");
    c.i2c_device = pca.text("device", c.i2c_device);
    c.i2c_address = static_cast<std::uint8_t>(pca.integer("address", 0x40, 0x03, 0x77));
    const auto sysfs = root.section("sysfs_pwm");
    c.pwm_chip = sysfs.text("chip", c.pwm_chip);
    c.mcu = load_mcu_config(root);
    return c;
}

OutputStack make_output(const OutputConfig& config, const std::vector<ThrusterChannel>& channels, const PwmRange& range) {
    OutputStack s;
    if (config.backend == "pca9685") {
        s.bus = std::make_unique<hardware::LinuxI2cBus>(config.i2c_device);
        s.output = std::make_unique<Pca9685Output>(*s.bus, config.i2c_address, channels, 50.0, range.neutral_us);
    } else if (config.backend == "sysfs-pwm") {
        s.output = std::make_unique<SysfsPwmOutput>(config.pwm_chip, channels, range.neutral_us);
    } else if (config.backend == "mcu") {
        s.output = std::make_unique<McuOutput>(config.mcu, channels, range);
    } else {
        s.output = std::make_unique<SimPwmOutput>();
    }
    return s;
}

}  // namespace tritonz::propulsion
