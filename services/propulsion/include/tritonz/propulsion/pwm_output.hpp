#pragma once
// Where pulse widths go. One interface, a backend per kind of hardware, chosen in config:
//   sim        the outputs exist only on propulsion/thrusters, which the simulator consumes
//   pca9685    a PCA9685 16-channel PWM chip on Linux i2c-dev, at 50 Hz
//   sysfs-pwm  the kernel's /sys/class/pwm interface (e.g. the Pi's hardware PWM)
//   mcu        the I/O board on a serial port (mcu_output.hpp, gateway/PROTOCOL.md)
// A backend that cannot reach its device throws OutputError at construction, with the reason.
// The hardware backends start at neutral, and go back to neutral when the process dies of a
// fatal signal (hardware/fatal_neutral.hpp).
// The drivers themselves live in services/hardware.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tritonz/common/config.hpp"
#include "tritonz/hardware/fatal_neutral.hpp"
#include "tritonz/hardware/i2c_bus.hpp"
#include "tritonz/hardware/pca9685.hpp"
#include "tritonz/hardware/sysfs_pwm.hpp"
#include "tritonz/propulsion/pwm_mapping.hpp"

namespace tritonz::propulsion {

using OutputError = hardware::HardwareError;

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

// The thrusters' channels of a PCA9685 (which may also carry the gripper servo: see pca9685.hpp
// for how two processes share the chip).
class Pca9685Output final : public PwmOutput {
public:
    Pca9685Output(hardware::I2cBus& bus, std::uint8_t address, std::vector<ThrusterChannel> channels,
                  double frequency_hz = 50.0, std::uint16_t neutral_us = 1500);
    void write(const std::vector<std::uint16_t>& pulse_us) override;
    std::string name() const override { return "pca9685"; }
    const hardware::Pca9685& chip() const { return chip_; }

private:
    hardware::Pca9685 chip_;
    std::vector<ThrusterChannel> channels_;
    hardware::FatalNeutral fatal_neutral_;  // neutral from the fatal-signal handler
};

class SysfsPwmOutput final : public PwmOutput {
public:
    // `chip` is a pwmchip folder, e.g. /sys/class/pwm/pwmchip0. Channels start at neutral.
    SysfsPwmOutput(std::string chip, std::vector<ThrusterChannel> channels, std::uint16_t neutral_us = 1500,
                   double frequency_hz = 50.0);
    void write(const std::vector<std::uint16_t>& pulse_us) override;
    std::string name() const override { return "sysfs-pwm"; }

private:
    std::vector<ThrusterChannel> channels_;
    hardware::SysfsPwmChip chip_;
    hardware::FatalNeutral fatal_neutral_;  // neutral from the fatal-signal handler
};

// The I/O board's serial link (the mcu backend, mcu_output.hpp).
struct McuConfig {
    std::string device = "/dev/ttyACM0";
    int baud = 115200;
    // One-way ESCs with a polarity relay per motor (the paper's build) instead of bidirectional ones.
    bool relays = false;
    std::uint16_t one_way_min_us = 1000;  // stopped
    std::uint16_t one_way_max_us = 2000;  // full
};
McuConfig load_mcu_config(const ConfigSection& root);

struct OutputConfig {
    std::string backend = "sim";
    std::string i2c_device = "/dev/i2c-1";
    std::uint8_t i2c_address = 0x40;
    std::string pwm_chip = "/sys/class/pwm/pwmchip0";
    McuConfig mcu;
};

OutputConfig load_output_config(const ConfigSection& root);

// Owns the bus when it needs one. Throws OutputError when the device cannot be opened.
struct OutputStack {
    std::unique_ptr<hardware::I2cBus> bus;
    std::unique_ptr<PwmOutput> output;
};
OutputStack make_output(const OutputConfig& config, const std::vector<ThrusterChannel>& channels, const PwmRange& range);

}  // namespace tritonz::propulsion
