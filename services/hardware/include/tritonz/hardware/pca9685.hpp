#pragma once
// The NXP PCA9685 16-channel PWM chip, the usual ESC and servo driver on a Pi.
//
// Sharing one chip between processes (propulsion drives the thrusters, manipulation the gripper
// servo, on channels of the same board): the chip has one oscillator and one prescaler for all
// 16 channels, and configuring it means putting the oscillator to sleep, which stops every
// channel's pulses. So:
//   - a chip found asleep (as at power-on) is configured by whoever opens it first;
//   - a chip found running at the wanted frequency is joined, not touched: the joiner writes
//     only its own channels' registers and never MODE1, MODE2 or PRE_SCALE;
//   - a chip found running at another frequency is an error, not a restart: the two configs
//     disagree, and "fixing" it would glitch the other process's outputs.
// Each channel's four registers are written in one I2C transaction, which i2c-dev does not
// interleave with another process's, so two processes never corrupt each other's channels.

#include <cstdint>
#include <optional>

#include "tritonz/hardware/i2c_bus.hpp"

namespace tritonz::hardware {

class Pca9685 {
public:
    // Registers (NXP PCA9685 datasheet, section 7.3).
    static constexpr std::uint8_t kMode1 = 0x00;
    static constexpr std::uint8_t kMode2 = 0x01;
    static constexpr std::uint8_t kLed0OnL = 0x06;  // 4 registers per channel: ON_L, ON_H, OFF_L, OFF_H
    static constexpr std::uint8_t kPrescale = 0xFE;
    static constexpr std::uint8_t kMode1Sleep = 0x10;
    static constexpr std::uint8_t kMode1AutoIncrement = 0x20;
    static constexpr std::uint8_t kMode1Restart = 0x80;
    static constexpr std::uint8_t kMode2OutDrv = 0x04;  // totem-pole outputs, what ESC and servo inputs want
    static constexpr double kOscillatorHz = 25e6;
    static constexpr int kChannels = 16;

    // Configures or joins the chip as described above. Throws HardwareError when the chip does
    // not answer or runs at another frequency.
    Pca9685(I2cBus& bus, std::uint8_t address, double frequency_hz = 50.0);

    // Pulse of `us` microseconds on `channel`, starting at count 0 of each period.
    void set_pulse_us(int channel, std::uint16_t us);
    std::uint16_t counts_for(std::uint16_t us) const;
    // The pulse `channel` carries now, read back from the chip; empty when this process
    // configured the chip (a chip found asleep had no pulses) or the channel is off. A servo
    // service that restarts resumes from here instead of moving the servo.
    std::optional<std::uint16_t> pulse_us(int channel) const;
    static std::uint8_t prescale_for(double frequency_hz);
    bool configured_here() const { return configured_here_; }  // false: joined a running chip
    std::uint8_t address() const { return address_; }

    // The bytes that set_pulse_us would write for `channel`, for a fatal-signal handler that can
    // only call write(2): register address then ON_L, ON_H, OFF_L, OFF_H.
    struct RawWrite {
        std::uint8_t bytes[5];
    };
    RawWrite raw_pulse(int channel, std::uint16_t us) const;

private:
    I2cBus& bus_;
    std::uint8_t address_;
    double period_us_;
    bool configured_here_ = false;
};

}  // namespace tritonz::hardware
