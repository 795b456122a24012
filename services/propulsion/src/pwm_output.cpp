#include "tritonz/propulsion/pwm_output.hpp"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

namespace tritonz::propulsion {

namespace {
std::string errno_text() { return std::strerror(errno); }
}  // namespace

// ---- Linux i2c-dev ----

LinuxI2cBus::LinuxI2cBus(const std::string& device) : device_(device) {
    fd_ = ::open(device.c_str(), O_RDWR | O_CLOEXEC);
    if (fd_ < 0) {
        throw OutputError("cannot open I2C bus " + device + ": " + errno_text() +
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
        throw OutputError("I2C " + device_ + ": cannot address device 0x" + std::to_string(address) + ": " + errno_text());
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
        throw OutputError("I2C " + device_ + ": write to register " + std::to_string(reg) + " failed: " + errno_text());
    }
}

std::uint8_t LinuxI2cBus::read_register(std::uint8_t address, std::uint8_t reg) {
    select(address);
    std::uint8_t value = 0;
    if (::write(fd_, &reg, 1) != 1 || ::read(fd_, &value, 1) != 1) {
        throw OutputError("I2C " + device_ + ": read of register " + std::to_string(reg) + " failed: " + errno_text());
    }
    return value;
}

// ---- PCA9685 ----

std::uint8_t Pca9685Output::prescale_for(double frequency_hz) {
    // Datasheet equation 1: prescale = round(osc / (4096 * rate)) - 1, limited to 3..255.
    const long v = std::lround(kOscillatorHz / (4096.0 * frequency_hz)) - 1;
    return static_cast<std::uint8_t>(std::clamp(v, 3L, 255L));
}

Pca9685Output::Pca9685Output(I2cBus& bus, std::uint8_t address, std::vector<ThrusterChannel> channels,
                             double frequency_hz, std::uint16_t neutral_us)
    : bus_(bus), address_(address), channels_(std::move(channels)) {
    const std::uint8_t prescale = prescale_for(frequency_hz);
    // The real period after rounding the prescaler, so pulse widths stay exact.
    period_us_ = 1e6 * 4096.0 * (prescale + 1) / kOscillatorHz;
    // PRE_SCALE can only be written while the oscillator sleeps.
    bus_.write_registers(address_, kMode1, {kMode1Sleep});
    bus_.write_registers(address_, kPrescale, {prescale});
    bus_.write_registers(address_, kMode2, {kMode2OutDrv});
    bus_.write_registers(address_, kMode1, {kMode1AutoIncrement});
    std::this_thread::sleep_for(std::chrono::microseconds(500));  // oscillator start-up, datasheet 7.3.1.1
    bus_.write_registers(address_, kMode1, {static_cast<std::uint8_t>(kMode1AutoIncrement | kMode1Restart)});
    write(std::vector<std::uint16_t>(channels_.size(), neutral_us));
}

std::uint16_t Pca9685Output::counts_for(std::uint16_t us) const {
    return static_cast<std::uint16_t>(std::clamp(std::lround(us * 4096.0 / period_us_), 0L, 4095L));
}

void Pca9685Output::write(const std::vector<std::uint16_t>& pulse_us) {
    for (std::size_t i = 0; i < channels_.size() && i < pulse_us.size(); ++i) {
        const std::uint16_t off = counts_for(pulse_us[i]);
        const auto reg = static_cast<std::uint8_t>(kLed0OnL + 4 * channels_[i].channel);
        bus_.write_registers(address_, reg,
                             {0x00, 0x00, static_cast<std::uint8_t>(off & 0xFF), static_cast<std::uint8_t>(off >> 8)});
    }
}

// ---- sysfs PWM ----

SysfsPwmOutput::SysfsPwmOutput(std::string chip, std::vector<ThrusterChannel> channels, std::uint16_t neutral_us,
                               double frequency_hz)
    : chip_(std::move(chip)), channels_(std::move(channels)) {
    namespace fs = std::filesystem;
    if (!fs::is_directory(chip_) || !fs::exists(chip_ + "/export")) {
        throw OutputError("PWM chip " + chip_ + " not found (is the PWM overlay enabled?)");
    }
    const long period_ns = std::lround(1e9 / frequency_hz);
    for (const auto& c : channels_) {
        const std::string dir = chip_ + "/pwm" + std::to_string(c.channel);
        if (!fs::is_directory(dir)) {
            put(chip_ + "/export", std::to_string(c.channel));
            // The kernel creates the folder asynchronously (udev may also fix permissions).
            for (int i = 0; i < 100 && !fs::is_directory(dir); ++i) {
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
            }
            if (!fs::is_directory(dir)) {
                throw OutputError("PWM channel " + dir + " did not appear after export");
            }
        }
        put(dir + "/period", std::to_string(period_ns));
        put(dir + "/duty_cycle", std::to_string(static_cast<long>(neutral_us) * 1000));
        put(dir + "/enable", "1");
    }
}

void SysfsPwmOutput::put(const std::string& path, const std::string& value) const {
    std::ofstream out(path);
    out << value;
    out.flush();
    if (!out) {
        throw OutputError("cannot write '" + value + "' to " + path + ": " + errno_text());
    }
}

void SysfsPwmOutput::write(const std::vector<std::uint16_t>& pulse_us) {
    for (std::size_t i = 0; i < channels_.size() && i < pulse_us.size(); ++i) {
        put(chip_ + "/pwm" + std::to_string(channels_[i].channel) + "/duty_cycle",
            std::to_string(static_cast<long>(pulse_us[i]) * 1000));
    }
}

// ---- selection ----

OutputConfig load_output_config(const ConfigSection& root) {
    OutputConfig c;
    c.backend = root.choice("backend", "sim", {"sim", "pca9685", "sysfs-pwm"});
    const auto pca = root.section("pca9685");
    c.i2c_device = pca.text("device", c.i2c_device);
    c.i2c_address = static_cast<std::uint8_t>(pca.integer("address", 0x40, 0x03, 0x77));
    const auto sysfs = root.section("sysfs_pwm");
    c.pwm_chip = sysfs.text("chip", c.pwm_chip);
    return c;
}

OutputStack make_output(const OutputConfig& config, const std::vector<ThrusterChannel>& channels, const PwmRange& range) {
    OutputStack s;
    if (config.backend == "pca9685") {
        s.bus = std::make_unique<LinuxI2cBus>(config.i2c_device);
        s.output = std::make_unique<Pca9685Output>(*s.bus, config.i2c_address, channels, 50.0, range.neutral_us);
    } else if (config.backend == "sysfs-pwm") {
        s.output = std::make_unique<SysfsPwmOutput>(config.pwm_chip, channels, range.neutral_us);
    } else {
        s.output = std::make_unique<SimPwmOutput>();
    }
    return s;
}

}  // namespace tritonz::propulsion
