#pragma once
// What PWM outputs fall back to when their process dies without running its shutdown (abort,
// a crash, an uncaught exception): a PCA9685 or a sysfs PWM channel otherwise keeps producing
// the last pulse it was given, and an ESC at full throttle stays there. While a FatalNeutral
// lives, the fatal-signal handler (tritonz/common/fatal.hpp) writes the neutral pulse to each
// channel through the device the process already has open: precomputed frames and write(2) or
// ioctl(2) only. SIGKILL and power loss run no handler: ExecStopPost (`--write-neutral`) covers
// the first, the ESCs' own signal-loss behaviour the second (docs/operating.md, "When a service dies").

#include <cstdint>
#include <vector>

#include "tritonz/common/fatal.hpp"
#include "tritonz/hardware/i2c_bus.hpp"
#include "tritonz/hardware/pca9685.hpp"
#include "tritonz/hardware/sysfs_pwm.hpp"

namespace tritonz::hardware {

class FatalNeutral {
public:
    FatalNeutral(I2cBus& bus, const Pca9685& chip, const std::vector<int>& channels, std::uint16_t neutral_us);
    FatalNeutral(const SysfsPwmChip& chip, const std::vector<int>& channels, std::uint16_t neutral_us);
    FatalNeutral(const FatalNeutral&) = delete;
    FatalNeutral& operator=(const FatalNeutral&) = delete;

    // What the handler runs; async-signal-safe.
    void write_now() const noexcept;

private:
    static void on_fatal(void* self) noexcept;

    I2cBus* bus_ = nullptr;
    std::uint8_t address_ = 0;
    std::vector<Pca9685::RawWrite> frames_;
    const SysfsPwmChip* sysfs_ = nullptr;
    std::vector<int> channels_;
    std::uint16_t neutral_us_ = 1500;
    ScopedFatalHook hook_;  // last: registered once everything the handler reads exists
};

}  // namespace tritonz::hardware
