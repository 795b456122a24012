#include "tritonz/manipulation/servo_output.hpp"

#include "tritonz/common/serial_protocol.hpp"
#include "tritonz/hardware/serial_port.hpp"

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

// The board keeps a servo's last pulse by itself (the grip), so a frame per change is enough.
class McuServo final : public ServoOutput {
public:
    McuServo(const std::string& device, int baud, int channel, std::uint16_t start_us)
        : port_(device, baud), channel_(static_cast<std::uint8_t>(channel)) {
        port_.write_all(std::vector<std::uint8_t>{0});  // ends any half frame the board holds
        write(start_us);
    }
    void write(std::uint16_t us) override {
        try {
            port_.write_all(serial::encode_frame(serial::to_frame(serial::ServoMsg{channel_, us}, ++seq_)));
        } catch (const hardware::DeviceGone& e) {
            throw hardware::HardwareError(std::string("I/O board: ") + e.what());
        }
    }
    std::optional<std::uint16_t> resume_pulse() const override { return std::nullopt; }
    std::string name() const override { return "mcu"; }

private:
    hardware::SerialPort port_;
    std::uint8_t channel_;
    std::uint16_t seq_ = 0;
};

}  // namespace

ServoConfig load_servo_config(const ConfigSection& root) {
    ServoConfig c;
    c.backend = root.choice("backend", c.backend, {"sim", "pca9685", "sysfs-pwm", "mcu"});
    const auto pca = root.section("pca9685");
    c.i2c_device = pca.text("device", c.i2c_device);
    c.i2c_address = static_cast<std::uint8_t>(pca.integer("address", c.i2c_address, 0x03, 0x77));
    c.pca9685_channel = static_cast<int>(pca.integer("channel", c.pca9685_channel, 0, 15));
    const auto sysfs = root.section("sysfs_pwm");
    c.pwm_chip = sysfs.text("chip", c.pwm_chip);
    c.pwm_channel = static_cast<int>(sysfs.integer("channel", c.pwm_channel, 0, 63));
    const auto mcu = root.section("mcu");
    c.mcu_device = mcu.text("device", c.mcu_device);
    c.mcu_baud = static_cast<int>(mcu.integer("baud", c.mcu_baud, 9600, 921600));
    c.mcu_channel = static_cast<int>(mcu.integer("channel", c.mcu_channel, 0, 15));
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
    } else if (config.backend == "mcu") {
        s.output = std::make_unique<McuServo>(config.mcu_device, config.mcu_baud, config.mcu_channel, start_us);
    } else {
        s.output = std::make_unique<SimServo>();
    }
    return s;
}

}  // namespace tritonz::manipulation
