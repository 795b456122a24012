#pragma once
// Where the gripper servo's pulse goes, chosen in config like propulsion's outputs:
//   sim        nowhere: the pulse travels on manipulation/state, which the simulator's servo
//              follows; the simulator reports the jaws' real position back on sim/sensors
//   pca9685    one channel of the PCA9685 that also drives the thrusters (pca9685.hpp: the
//              second process joins the running chip and writes only its own channel)
//   sysfs-pwm  a kernel PWM channel
//   mcu        a servo output of the I/O board, as Servo frames on its serial port
//              (gateway/PROTOCOL.md), sent whenever the pulse changes
// Unlike a thruster, a servo is not made neutral when the process dies: the last pulse is the
// grip, and keeping it is what holds the object. A restarted service reads the pulse back and
// resumes from it.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "tritonz/common/config.hpp"
#include "tritonz/hardware/i2c_bus.hpp"
#include "tritonz/hardware/pca9685.hpp"
#include "tritonz/hardware/sysfs_pwm.hpp"

namespace tritonz::manipulation {

class ServoOutput {
public:
    virtual ~ServoOutput() = default;
    virtual void write(std::uint16_t pulse_us) = 0;  // throws hardware::HardwareError
    // The pulse the servo already had when this process opened it (after a restart).
    virtual std::optional<std::uint16_t> resume_pulse() const = 0;
    virtual std::string name() const = 0;
};

struct ServoConfig {
    std::string backend = "sim";
    std::string i2c_device = "/dev/i2c-1";
    std::uint8_t i2c_address = 0x40;
    int pca9685_channel = 6;
    std::string pwm_chip = "/sys/class/pwm/pwmchip0";
    int pwm_channel = 1;
    std::string mcu_device = "/dev/ttyACM0";
    int mcu_baud = 115200;
    int mcu_channel = 6;
};
ServoConfig load_servo_config(const ConfigSection& root);

// Owns the bus when it needs one. `start_us` is written when there is nothing to resume from.
// Throws hardware::HardwareError when the device cannot be opened.
struct ServoStack {
    std::unique_ptr<hardware::I2cBus> bus;
    std::unique_ptr<ServoOutput> output;
};
ServoStack make_servo(const ServoConfig& config, std::uint16_t start_us);

// The PCA9685 backend on any bus (tests give it a fake one).
std::unique_ptr<ServoOutput> make_pca9685_servo(hardware::I2cBus& bus, std::uint8_t address, int channel, std::uint16_t start_us);

}  // namespace tritonz::manipulation
