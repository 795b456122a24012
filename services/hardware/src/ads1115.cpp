#include "tritonz/hardware/ads1115.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <thread>

#include "tritonz/hardware/hardware_error.hpp"

namespace tritonz::hardware {

namespace {
constexpr std::array kFullScales{6.144, 4.096, 2.048, 1.024, 0.512, 0.256};  // PGA[2:0] = index

int pga_code(double full_scale_v) {
    for (std::size_t i = 0; i < kFullScales.size(); ++i) {
        if (std::abs(kFullScales[i] - full_scale_v) < 1e-6) {
            return static_cast<int>(i);
        }
    }
    throw HardwareError("ADS1115 has no full scale of " + std::to_string(full_scale_v) +
                        " V (6.144, 4.096, 2.048, 1.024, 0.512, 0.256)");
}
}  // namespace

std::uint16_t Ads1115::config_word(Input input, double full_scale_v) {
    // OS=1 (start), MUX, PGA, MODE=1 (single shot), DR=100 (128 SPS), comparator off (COMP_QUE=11).
    return static_cast<std::uint16_t>(0x8000 | (static_cast<int>(input) << 12) | (pga_code(full_scale_v) << 9) | 0x0100 |
                                      (0b100 << 5) | 0x0003);
}

Ads1115::Reading Ads1115::read(Input input, double full_scale_v) {
    const std::uint16_t config = config_word(input, full_scale_v);
    bus_.write_registers(address_, kConfig, {static_cast<std::uint8_t>(config >> 8), static_cast<std::uint8_t>(config & 0xFF)});
    // 128 SPS: one conversion takes 7.8 ms. OS reads 1 again when it is done.
    bool done = false;
    for (int i = 0; i < 10 && !done; ++i) {
        const auto c = bus_.read_registers(address_, kConfig, 2);
        done = (c.at(0) & 0x80) != 0;
        if (!done) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
    }
    if (!done) {
        throw HardwareError("ADS1115 at " + hex_byte(address_) + " did not finish a conversion within 20 ms");
    }
    const auto v = bus_.read_registers(address_, kConversion, 2);
    Reading r;
    r.raw = static_cast<std::int16_t>((v.at(0) << 8) | v.at(1));
    r.volts = r.raw * full_scale_v / 32768.0;
    r.at_rail = r.raw == 32767 || r.raw == -32768;
    return r;
}

}  // namespace tritonz::hardware
