#include "tritonz/hardware/i2c_bus.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace tritonz::hardware {

namespace {
std::string errno_text() { return std::strerror(errno); }
}  // namespace

LinuxI2cBus::LinuxI2cBus(const std::string& device) : device_(device) {
    fd_ = ::open(device.c_str(), O_RDWR | O_CLOEXEC);
    if (fd_ < 0) {
        throw HardwareError("cannot open I2C bus " + device + ": " + errno_text() +
                            " (is i2c enabled, and is this user in group i2c?)");
    }
}

LinuxI2cBus::~LinuxI2cBus() {
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

void LinuxI2cBus::select(std::uint8_t address) {
    if (selected_ == address) {
        return;
    }
    if (::ioctl(fd_, I2C_SLAVE, address) < 0) {
        throw HardwareError("I2C " + device_ + ": cannot address device " + hex_byte(address) + ": " + errno_text());
    }
    selected_ = address;
}

void LinuxI2cBus::write_registers(std::uint8_t address, std::uint8_t reg, const std::vector<std::uint8_t>& bytes) {
    select(address);
    std::vector<std::uint8_t> frame;
    frame.reserve(bytes.size() + 1);
    frame.push_back(reg);
    frame.insert(frame.end(), bytes.begin(), bytes.end());
    if (::write(fd_, frame.data(), frame.size()) != static_cast<ssize_t>(frame.size())) {
        throw HardwareError("I2C " + device_ + ": write to register " + std::to_string(reg) + " failed: " + errno_text());
    }
}

std::uint8_t LinuxI2cBus::read_register(std::uint8_t address, std::uint8_t reg) {
    select(address);
    std::uint8_t value = 0;
    if (::write(fd_, &reg, 1) != 1 || ::read(fd_, &value, 1) != 1) {
        throw HardwareError("I2C " + device_ + ": read of register " + std::to_string(reg) + " failed: " + errno_text());
    }
    return value;
}

std::vector<std::uint8_t> LinuxI2cBus::read_registers(std::uint8_t address, std::uint8_t reg, std::size_t count) {
    select(address);
    std::vector<std::uint8_t> out(count);
    if (::write(fd_, &reg, 1) != 1 || ::read(fd_, out.data(), count) != static_cast<ssize_t>(count)) {
        throw HardwareError("I2C " + device_ + ": read of " + std::to_string(count) + " bytes at register " +
                            std::to_string(reg) + " failed: " + errno_text());
    }
    return out;
}

bool LinuxI2cBus::write_signal_safe(std::uint8_t address, const std::uint8_t* frame, std::uint16_t size) noexcept {
    i2c_msg msg{};
    msg.addr = address;
    msg.flags = 0;
    msg.len = size;
    msg.buf = const_cast<std::uint8_t*>(frame);  // the kernel only reads a write message's buffer
    i2c_rdwr_ioctl_data transfer{&msg, 1};
    return ::ioctl(fd_, I2C_RDWR, &transfer) >= 0;
}

}  // namespace tritonz::hardware
