#pragma once
// A register-level PCA9685 on a fake I2C bus, for tests of anything that drives one: auto-
// increment, PRE_SCALE writable only in sleep, and a record of every oscillator stop.

#include <array>
#include <string>
#include <vector>

#include "tritonz/hardware/pca9685.hpp"

namespace tritonz::hardware {

class FakePca9685Bus final : public I2cBus {
public:
    static constexpr std::uint8_t kAddress = 0x40;
    std::array<std::uint8_t, 256> regs{};
    std::vector<std::string> log;
    int sleeps = 0;  // times MODE1's SLEEP bit was set: each stops every channel's pulses

    FakePca9685Bus() {
        regs[Pca9685::kMode1] = 0x11;  // power-on: SLEEP | ALLCALL
        regs[Pca9685::kPrescale] = 0x1E;
    }

    void write_registers(std::uint8_t address, std::uint8_t reg, const std::vector<std::uint8_t>& bytes) override {
        if (address != kAddress) {
            throw HardwareError("I2C fake: no device at address " + std::to_string(address));
        }
        const bool auto_increment = (regs[Pca9685::kMode1] & Pca9685::kMode1AutoIncrement) != 0;
        for (std::size_t i = 0; i < bytes.size(); ++i) {
            const auto r = static_cast<std::uint8_t>(auto_increment ? reg + i : reg);
            if (r == Pca9685::kPrescale && (regs[Pca9685::kMode1] & Pca9685::kMode1Sleep) == 0) {
                log.push_back("prescale write ignored: not sleeping");
                continue;
            }
            if (r == Pca9685::kMode1 && (bytes[i] & Pca9685::kMode1Sleep) != 0) {
                ++sleeps;
            }
            regs[r] = bytes[i];
        }
    }
    // Applies the frame like write_registers, without allocating (it runs in signal handlers).
    bool write_signal_safe(std::uint8_t address, const std::uint8_t* frame, std::uint16_t size) noexcept override {
        if (address != kAddress || size < 1) return false;
        const bool auto_increment = (regs[Pca9685::kMode1] & Pca9685::kMode1AutoIncrement) != 0;
        for (std::uint16_t i = 1; i < size; ++i) {
            regs[static_cast<std::uint8_t>(auto_increment ? frame[0] + i - 1 : frame[0])] = frame[i];
        }
        ++signal_safe_writes;
        return true;
    }
    int signal_safe_writes = 0;

    std::uint8_t read_register(std::uint8_t address, std::uint8_t reg) override {
        if (address != kAddress) {
            throw HardwareError("I2C fake: no device at address " + std::to_string(address));
        }
        return regs[reg];
    }

    std::uint16_t off_count(int channel) const {
        const auto base = static_cast<std::size_t>(Pca9685::kLed0OnL + 4 * channel);
        return static_cast<std::uint16_t>(regs[base + 2] | ((regs[base + 3] & 0x0F) << 8));
    }
};

}  // namespace tritonz::hardware
