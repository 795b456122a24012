#include "tritonz/manipulation/servo_output.hpp"

namespace tritonz::manipulation {

namespace {

class SimServo final : public ServoOutput {
public:
    void write(std::uint16_t) override {}
    std::optional<std::uint16_t> resume_pulse() const override { return std::nullopt; }
    std::string name() const override { return "sim"; }
};

class Pca9685Servo final : public ServoOutput {
public:
    Pca9685Servo(hardware::I2cBus& bus, std::uint8_t address, int channel, std::uint16_t start_us)
        : chip_(bus, address), channel_(channel), resume_(chip_.pulse_us(channel)) {
        chip_.set_pulse_us(channel_, resume_.value_or(start_us));
    }
    void write(std::uint16_t us) override { chip_.set_pulse_us(channel_, us); }
    std::optional<std::uint16_t> resume_pulse() const override { return resume_; }
    std::string name() const override { return "pca9685"; }

private:
    hardware::Pca9685 chip_;
    int channel_;
    std::optional<std::uint16_t> resume_;
};

class SysfsServo final : public ServoOutput {
public:
    SysfsServo(const std::string& chip, int channel, std::uint16_t start_us)
        : resume_(hardware::SysfsPwmChip::running_pulse_us(chip, channel)),
          chip_(chip, {channel}, resume_.value_or(start_us)),
          channel_(channel) {}
    void write(std::uint16_t us) override { chip_.set_pulse_us(channel_, us); }
    std::optional<std::uint16_t> resume_pulse() const override { return resume_; }
    std::string name() const override { return "sysfs-pwm"; }

private:
    std::optional<std::uint16_t> resume_;
    hardware::SysfsPwmChip chip_;
    int channel_;
};

}  // namespace

ServoConfig load_servo_config(const ConfigSection& root) {
    ServoConfig c;
    c.backend = root.choice("backend", c.backend, {"sim", "pca9685", "sysfs-pwm"});
    const auto pca = root.section("pca9685");
    c.i2c_device = pca.text("device", c.i2c_device);
    c.i2c_address = static_cast<std::uint8_t>(pca.integer("address", c.i2c_address, 0x03, 0x77));
    c.pca9685_channel = static_cast<int>(pca.integer("channel", c.pca9685_channel, 0, 15));
    const auto sysfs = root.section("sysfs_pwm");
    c.pwm_chip = sysfs.text("chip", c.pwm_chip);
    c.pwm_channel = static_cast<int>(sysfs.integer("channel", c.pwm_channel, 0, 63));
    return c;
}

std::unique_ptr<ServoOutput> make_pca9685_servo(hardware::I2cBus& bus, std::uint8_t address, int channel, std::uint16_t start_us) {
    return std::make_unique<Pca9685Servo>(bus, address, channel, start_us);
}

ServoStack make_servo(const ServoConfig& config, std::uint16_t start_us) {
    ServoStack s;
    if (config.backend == "pca9685") {
        s.bus = std::make_unique<hardware::LinuxI2cBus>(config.i2c_device);
        s.output = make_pca9685_servo(*s.bus, config.i2c_address, config.pca9685_channel, start_us);
    } else if (config.backend == "sysfs-pwm") {
        s.output = std::make_unique<SysfsServo>(config.pwm_chip, config.pwm_channel, start_us);
    } else {
        s.output = std::make_unique<SimServo>();
    }
    return s;
}

}  // namespace tritonz::manipulation
