#include "tritonz/hardware/sysfs_pwm.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

namespace tritonz::hardware {

SysfsPwmChip::SysfsPwmChip(std::string chip, const std::vector<int>& channels, std::uint16_t initial_us,
                           double frequency_hz)
    : chip_(std::move(chip)) {
    namespace fs = std::filesystem;
    if (!fs::is_directory(chip_) || !fs::exists(chip_ + "/export")) {
        throw HardwareError("PWM chip " + chip_ + " not found (is the PWM overlay enabled?)");
    }
    const long period_ns = std::lround(1e9 / frequency_hz);
    for (const int c : channels) {
        const std::string dir = chip_ + "/pwm" + std::to_string(c);
        if (!fs::is_directory(dir)) {
            put(chip_ + "/export", std::to_string(c));
            // The kernel creates the folder asynchronously (udev may also fix permissions).
            for (int i = 0; i < 100 && !fs::is_directory(dir); ++i) {
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
            }
            if (!fs::is_directory(dir)) {
                throw HardwareError("PWM channel " + dir + " did not appear after export");
            }
        }
        put(dir + "/period", std::to_string(period_ns));
        set_pulse_us(c, initial_us);
        put(dir + "/enable", "1");
        const int fd = ::open(duty_cycle_path(c).c_str(), O_WRONLY | O_CLOEXEC);
        if (fd < 0) {
            throw HardwareError("cannot open " + duty_cycle_path(c) + ": " + std::strerror(errno));
        }
        duty_fds_.emplace_back(c, fd);
    }
}

SysfsPwmChip::~SysfsPwmChip() {
    for (const auto& [channel, fd] : duty_fds_) {
        ::close(fd);
    }
}

bool SysfsPwmChip::set_pulse_signal_safe(int channel, std::uint16_t us) const noexcept {
    // Nanoseconds as decimal text, without snprintf (not async-signal-safe).
    char text[16];
    int n = 0;
    char digits[16];
    unsigned long ns = static_cast<unsigned long>(us) * 1000ul;
    do {
        digits[n++] = static_cast<char>('0' + ns % 10);
        ns /= 10;
    } while (ns != 0 && n < 15);
    for (int i = 0; i < n; ++i) {
        text[i] = digits[n - 1 - i];
    }
    const int fd = duty_fd(channel);
    if (fd < 0) return false;
    // sysfs takes the value at offset 0; in a test's plain file, ftruncate drops a longer old
    // value's tail (on sysfs it is a no-op or fails harmlessly). Writing before truncating means
    // a process killed in between never leaves the file empty.
    const bool ok = ::lseek(fd, 0, SEEK_SET) == 0 && ::write(fd, text, static_cast<std::size_t>(n)) == n;
    (void)::ftruncate(fd, n);
    return ok;
}

int SysfsPwmChip::duty_fd(int channel) const noexcept {
    for (const auto& [c, fd] : duty_fds_) {
        if (c == channel) return fd;
    }
    return -1;
}

std::string SysfsPwmChip::duty_cycle_path(int channel) const {
    return chip_ + "/pwm" + std::to_string(channel) + "/duty_cycle";
}

void SysfsPwmChip::set_pulse_us(int channel, std::uint16_t us) const {
    // Once the channel is open, every tick reuses its descriptor: no open/close 300 times a
    // second, and no O_TRUNC that a kill could leave as an empty file.
    if (duty_fd(channel) >= 0) {
        if (!set_pulse_signal_safe(channel, us)) {
            throw HardwareError("cannot write " + std::to_string(us) + " us to " + duty_cycle_path(channel) + ": " +
                                std::strerror(errno));
        }
        return;
    }
    put(duty_cycle_path(channel), std::to_string(static_cast<long>(us) * 1000));
}

void SysfsPwmChip::put(const std::string& path, const std::string& value) const {
    std::ofstream out(path);
    out << value;
    out.flush();
    if (!out) {
        throw HardwareError("cannot write '" + value + "' to " + path + ": " + std::strerror(errno));
    }
}

}  // namespace tritonz::hardware

namespace tritonz::hardware {

std::optional<std::uint16_t> SysfsPwmChip::running_pulse_us(const std::string& chip, int channel) {
    const std::string dir = chip + "/pwm" + std::to_string(channel);
    int enabled = 0;
    long duty_ns = 0;
    std::ifstream(dir + "/enable") >> enabled;
    std::ifstream(dir + "/duty_cycle") >> duty_ns;
    if (enabled != 1 || duty_ns <= 0 || duty_ns > 65'535'000) {
        return std::nullopt;
    }
    return static_cast<std::uint16_t>(duty_ns / 1000);
}

}  // namespace tritonz::hardware
