#pragma once
// Raw register access to devices on one I2C bus. The Linux backend uses i2c-dev; tests use a fake
// register model (fake_pca9685.hpp).

#include <cstdint>
#include <string>
#include <vector>

#include "tritonz/hardware/hardware_error.hpp"

namespace tritonz::hardware {

class I2cBus {
public:
    virtual ~I2cBus() = default;
    // Writes `bytes` starting at register `reg` in one transaction (the device auto-increments
    // where it can). Throws HardwareError.
    virtual void write_registers(std::uint8_t address, std::uint8_t reg, const std::vector<std::uint8_t>& bytes) = 0;
    virtual std::uint8_t read_register(std::uint8_t address, std::uint8_t reg) = 0;
    // `count` bytes from register `reg` in one transaction (e.g. an ADS1115's 16-bit registers,
    // most significant byte first). The default reads byte by byte, for register-file fakes.
    virtual std::vector<std::uint8_t> read_registers(std::uint8_t address, std::uint8_t reg, std::size_t count) {
        std::vector<std::uint8_t> out;
        for (std::size_t i = 0; i < count; ++i) {
            out.push_back(read_register(address, static_cast<std::uint8_t>(reg + i)));
        }
        return out;
    }
    // One transaction of `frame` (register address, then data) to `address`, from a fatal-signal
    // handler: no allocation, no exception, no state shared with the other methods.
    virtual bool write_signal_safe(std::uint8_t address, const std::uint8_t* frame, std::uint16_t size) noexcept = 0;
};

class LinuxI2cBus final : public I2cBus {
public:
    explicit LinuxI2cBus(const std::string& device);  // e.g. /dev/i2c-1; throws when it cannot be opened
    ~LinuxI2cBus() override;
    LinuxI2cBus(const LinuxI2cBus&) = delete;
    LinuxI2cBus& operator=(const LinuxI2cBus&) = delete;
    void write_registers(std::uint8_t address, std::uint8_t reg, const std::vector<std::uint8_t>& bytes) override;
    std::uint8_t read_register(std::uint8_t address, std::uint8_t reg) override;
    std::vector<std::uint8_t> read_registers(std::uint8_t address, std::uint8_t reg, std::size_t count) override;
    // I2C_RDWR carries the address in the message, so it does not depend on (or disturb) the
    // I2C_SLAVE address another thread may be in the middle of using.
    bool write_signal_safe(std::uint8_t address, const std::uint8_t* frame, std::uint16_t size) noexcept override;
    int fd() const { return fd_; }

private:
    void select(std::uint8_t address);
    std::string device_;
    int fd_ = -1;
    int selected_ = -1;
};

}  // namespace tritonz::hardware
