#include "tritonz/hardware/fatal_neutral.hpp"

namespace tritonz::hardware {

FatalNeutral::FatalNeutral(I2cBus& bus, const Pca9685& chip, const std::vector<int>& channels, std::uint16_t neutral_us)
    : bus_(&bus), address_(chip.address()), channels_(channels), neutral_us_(neutral_us), hook_(&on_fatal, this) {
    for (const int c : channels) {
        frames_.push_back(chip.raw_pulse(c, neutral_us));
    }
}

FatalNeutral::FatalNeutral(const SysfsPwmChip& chip, const std::vector<int>& channels, std::uint16_t neutral_us)
    : sysfs_(&chip), channels_(channels), neutral_us_(neutral_us), hook_(&on_fatal, this) {}

void FatalNeutral::write_now() const noexcept {
    for (const auto& frame : frames_) {
        bus_->write_signal_safe(address_, frame.bytes, sizeof(frame.bytes));
    }
    if (sysfs_ != nullptr) {
        for (const int c : channels_) {
            sysfs_->set_pulse_signal_safe(c, neutral_us_);
        }
    }
}

void FatalNeutral::on_fatal(void* self) noexcept { static_cast<const FatalNeutral*>(self)->write_now(); }

}  // namespace tritonz::hardware
