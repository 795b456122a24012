#pragma once
// The TI ADS1115 16-bit ADC on I2C, read in single-shot mode: the battery's divided voltage on
// one input, the current shunt across two others.

#include <cstdint>
#include <optional>

#include "tritonz/hardware/i2c_bus.hpp"

namespace tritonz::hardware {

class Ads1115 {
public:
    static constexpr std::uint8_t kConversion = 0x00;
    static constexpr std::uint8_t kConfig = 0x01;
    // Input multiplexer (datasheet table 8, MUX[2:0]).
    enum class Input : std::uint8_t { Diff01 = 0, Diff03 = 1, Diff13 = 2, Diff23 = 3, Ain0 = 4, Ain1 = 5, Ain2 = 6, Ain3 = 7 };

    struct Reading {
        double volts = 0;
        std::int16_t raw = 0;
        bool at_rail = false;  // the input sat at a full-scale code: the true value is unknown
    };

    Ads1115(I2cBus& bus, std::uint8_t address) : bus_(bus), address_(address) {}

    // One conversion of `input` at +-`full_scale_v` (6.144, 4.096, 2.048, 1.024, 0.512 or 0.256).
    // Polls the OS bit while the chip converts (8 ms at 128 samples/s). Throws HardwareError when
    // the chip does not answer or never finishes.
    Reading read(Input input, double full_scale_v);

    static std::uint16_t config_word(Input input, double full_scale_v);  // with OS set: start
    std::uint8_t address() const { return address_; }

private:
    I2cBus& bus_;
    std::uint8_t address_;
};

}  // namespace tritonz::hardware
