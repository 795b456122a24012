#include "tritonz/hardware/pca9685.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

namespace tritonz::hardware {


std::uint8_t Pca9685::prescale_for(double frequency_hz) {
    // Datasheet equation 1: prescale = round(osc / (4096 * rate)) - 1, limited to 3..255.
    const long v = std::lround(kOscillatorHz / (4096.0 * frequency_hz)) - 1;
    return static_cast<std::uint8_t>(std::clamp(v, 3L, 255L));
}

Pca9685::Pca9685(I2cBus& bus, std::uint8_t address, double frequency_hz) : bus_(bus), address_(address) {
    const std::uint8_t prescale = prescale_for(frequency_hz);
    // The real period after rounding the prescaler, so pulse widths stay exact.
    period_us_ = 1e6 * 4096.0 * (prescale + 1) / kOscillatorHz;

    const std::uint8_t mode1 = bus_.read_register(address_, kMode1);
    const bool running = (mode1 & kMode1Sleep) == 0;
    if (running) {
        const std::uint8_t current = bus_.read_register(address_, kPrescale);
        if (current != prescale) {
            const double current_hz = kOscillatorHz / (4096.0 * (current + 1));
            throw HardwareError("PCA9685 at " + hex_byte(address_) + " already runs at " +
                                std::to_string(std::lround(current_hz)) + " Hz (prescale " + std::to_string(current) +
                                "), not the " + std::to_string(std::lround(frequency_hz)) +
                                " Hz configured here; another process drives it: give both the same frequency");
        }
        if ((mode1 & kMode1AutoIncrement) == 0) {
            throw HardwareError("PCA9685 at " + hex_byte(address_) +
                                " runs without register auto-increment; it was configured by something else");
        }
        return;  // joined: only our channels' registers are ever written
    }
    // PRE_SCALE can only be written while the oscillator sleeps.
    bus_.write_registers(address_, kMode1, {kMode1Sleep});
    bus_.write_registers(address_, kPrescale, {prescale});
    bus_.write_registers(address_, kMode2, {kMode2OutDrv});
    bus_.write_registers(address_, kMode1, {kMode1AutoIncrement});
    std::this_thread::sleep_for(std::chrono::microseconds(500));  // oscillator start-up, datasheet 7.3.1.1
    bus_.write_registers(address_, kMode1, {static_cast<std::uint8_t>(kMode1AutoIncrement | kMode1Restart)});
    configured_here_ = true;
}

std::uint16_t Pca9685::counts_for(std::uint16_t us) const {
    return static_cast<std::uint16_t>(std::clamp(std::lround(us * 4096.0 / period_us_), 0L, 4095L));
}

std::optional<std::uint16_t> Pca9685::pulse_us(int channel) const {
    if (configured_here_ || channel < 0 || channel >= kChannels) {
        return std::nullopt;
    }
    const auto reg = static_cast<std::uint8_t>(kLed0OnL + 4 * channel);
    const int on = bus_.read_register(address_, reg) | ((bus_.read_register(address_, reg + 1) & 0x0F) << 8);
    const int off_h = bus_.read_register(address_, reg + 3);
    const int off = bus_.read_register(address_, reg + 2) | ((off_h & 0x0F) << 8);
    if ((off_h & 0x10) != 0 || off == on) {
        return std::nullopt;  // full-off, or no pulse
    }
    const int counts = (off - on + 4096) % 4096;
    return static_cast<std::uint16_t>(std::lround(counts * period_us_ / 4096.0));
}

Pca9685::RawWrite Pca9685::raw_pulse(int channel, std::uint16_t us) const {
    const std::uint16_t off = counts_for(us);
    return RawWrite{{static_cast<std::uint8_t>(kLed0OnL + 4 * channel), 0x00, 0x00, static_cast<std::uint8_t>(off & 0xFF),
                     static_cast<std::uint8_t>(off >> 8)}};
}

void Pca9685::set_pulse_us(int channel, std::uint16_t us) {
    if (channel < 0 || channel >= kChannels) {
        throw HardwareError("PCA9685 has channels 0-15, not " + std::to_string(channel));
    }
    const auto raw = raw_pulse(channel, us);
    bus_.write_registers(address_, raw.bytes[0], {raw.bytes[1], raw.bytes[2], raw.bytes[3], raw.bytes[4]});
}

}  // namespace tritonz::hardware
