#pragma once
// The kernel's PWM class (/sys/class/pwm/pwmchipN), e.g. the Pi's two hardware PWM channels.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tritonz/hardware/hardware_error.hpp"

namespace tritonz::hardware {

class SysfsPwmChip {
public:
    // `chip` is a pwmchip folder. Each channel is exported if needed (the kernel creates pwmN
    // asynchronously), set to the period at `initial_us` and enabled. Throws HardwareError.
    SysfsPwmChip(std::string chip, const std::vector<int>& channels, std::uint16_t initial_us, double frequency_hz = 50.0);
    ~SysfsPwmChip();
    SysfsPwmChip(const SysfsPwmChip&) = delete;
    SysfsPwmChip& operator=(const SysfsPwmChip&) = delete;
    void set_pulse_us(int channel, std::uint16_t us) const;
    // The pulse an enabled channel of `chip` carries now (before this process opens it), or
    // empty: what a restarted servo service resumes from.
    static std::optional<std::uint16_t> running_pulse_us(const std::string& chip, int channel);
    // From a fatal-signal handler: write(2) to the duty_cycle file opened at construction.
    bool set_pulse_signal_safe(int channel, std::uint16_t us) const noexcept;
    std::string duty_cycle_path(int channel) const;
    const std::string& chip() const { return chip_; }

private:
    void put(const std::string& path, const std::string& value) const;
    int duty_fd(int channel) const noexcept;  // -1 until the channel is open
    std::string chip_;
    std::vector<std::pair<int, int>> duty_fds_;  // (channel, fd of its duty_cycle)
};

}  // namespace tritonz::hardware
