#pragma once
// Where pulse widths go. One interface, a backend per kind of hardware, chosen in config:
//   sim        the outputs exist only on propulsion/thrusters, which the simulator consumes
//   pca9685    a PCA9685 16-channel PWM chip on Linux i2c-dev, at 50 Hz
//   sysfs-pwm  the kernel's /sys/class/pwm interface (e.g. the Pi's hardware PWM)
// A backend that cannot reach its device throws OutputError at construction, with the reason.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tritonz/common/config.hpp"
#include "tritonz/propulsion/pwm_mapping.hpp"

namespace tritonz::propulsion {

class OutputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class PwmOutput {
public:
    virtual ~PwmOutput() = default;
    // Pulse widths in frame order; each goes to its thruster's channel.
    virtual void write(const std::vector<std::uint16_t>& pulse_us) = 0;
    virtual std::string name() const = 0;
};

class SimPwmOutput final : public PwmOutput {
public:
    void write(const std::vector<std::uint16_t>&) override {}
    std::string name() const override { return "sim"; }
};

// Raw register access to one I2C device address; the Linux backend and the test fake implement it.
class I2cBus {
public:
    virtual ~I2cBus() = default;
    // Writes `bytes` starting at register `reg` (the device auto-increments where it can).
    virtual void write_registers(std::uint8_t address, std::uint8_t reg, const std::vector<std::uint8_t>& bytes) = 0;
    virtual std::uint8_t read_register(std::uint8_t address, std::uint8_t reg) = 0;
};

class LinuxI2cBus final : public I2cBus {
public:
    explicit LinuxI2cBus(const std::string& device);  // e.g. /dev/i2c-1
    ~LinuxI2cBus() override;
    void write_registers(std::uint8_t address, std::uint8_t reg, const std::vector<std::uint8_t>& bytes) override;
    std::uint8_t read_register(std::uint8_t address, std::uint8_t reg) override;

private:
    void select(std::uint8_t address);
    std::string device_;
    int fd_ = -1;
    int selected_ = -1;
};

class Pca9685Output final : public PwmOutput {
public:
    // The chip's registers (NXP PCA9685 datasheet, section 7.3).
    static constexpr std::uint8_t kMode1 = 0x00;
    static constexpr std::uint8_t kMode2 = 0x01;
    static constexpr std::uint8_t kLed0OnL = 0x06;  // 4 registers per channel: ON_L, ON_H, OFF_L, OFF_H
    static constexpr std::uint8_t kAllLedOnL = 0xFA;
    static constexpr std::uint8_t kPrescale = 0xFE;
    static constexpr std::uint8_t kMode1Sleep = 0x10;
    static constexpr std::uint8_t kMode1AutoIncrement = 0x20;
    static constexpr std::uint8_t kMode1Restart = 0x80;
    static constexpr std::uint8_t kMode2OutDrv = 0x04;  // totem-pole outputs, what ESC inputs want
    static constexpr double kOscillatorHz = 25e6;

    Pca9685Output(I2cBus& bus, std::uint8_t address, std::vector<ThrusterChannel> channels, double frequency_hz = 50.0,
                  std::uint16_t neutral_us = 1500);
    void write(const std::vector<std::uint16_t>& pulse_us) override;
    std::string name() const override { return "pca9685"; }
    static std::uint8_t prescale_for(double frequency_hz);
    // 12-bit OFF count for a pulse of `us` at the configured frequency.
    std::uint16_t counts_for(std::uint16_t us) const;

private:
    I2cBus& bus_;
    std::uint8_t address_;
    std::vector<ThrusterChannel> channels_;
    double period_us_;
};

class SysfsPwmOutput final : public PwmOutput {
public:
    // `chip` is a pwmchip folder, e.g. /sys/class/pwm/pwmchip0. Channels are exported if needed,
    // set to a 20 ms period at neutral and enabled.
    SysfsPwmOutput(std::string chip, std::vector<ThrusterChannel> channels, std::uint16_t neutral_us = 1500,
                   double frequency_hz = 50.0);
    void write(const std::vector<std::uint16_t>& pulse_us) override;
    std::string name() const override { return "sysfs-pwm"; }

private:
    void put(const std::string& path, const std::string& value) const;
    std::string chip_;
    std::vector<ThrusterChannel> channels_;
};

struct OutputConfig {
    std::string backend = "sim";
    std::string i2c_device = "/dev/i2c-1";
    std::uint8_t i2c_address = 0x40;
    std::string pwm_chip = "/sys/class/pwm/pwmchip0";
};

OutputConfig load_output_config(const ConfigSection& root);

// Owns the bus when it needs one. Throws OutputError when the device cannot be opened.
struct OutputStack {
    std::unique_ptr<I2cBus> bus;
    std::unique_ptr<PwmOutput> output;
};
OutputStack make_output(const OutputConfig& config, const std::vector<ThrusterChannel>& channels, const PwmRange& range);

}  // namespace tritonz::propulsion
