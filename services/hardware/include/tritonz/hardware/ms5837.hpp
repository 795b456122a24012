#pragma once
// The TE MS5837-30BA pressure sensor (Blue Robotics' "Bar30") on I2C: reset, the calibration
// PROM with its CRC-4, D1 (pressure) and D2 (temperature) conversions at a chosen oversampling
// ratio, and the datasheet's first- and second-order temperature compensation (REV C2, pp. 10-12).

#include <array>
#include <cstdint>

#include "tritonz/common/clock.hpp"
#include "tritonz/hardware/i2c_bus.hpp"

namespace tritonz::hardware {

// C0 (CRC in bits 15..12, product version in 11..5) and C1..C6.
using Ms5837Prom = std::array<std::uint16_t, 7>;

// The datasheet's CRC-4 over the PROM with C0's CRC bits taken as zero (p.10).
std::uint8_t ms5837_crc4(const Ms5837Prom& prom);

// The datasheet's intermediate values, kept for the worked example on p.11.
struct Ms5837FirstOrder {
    std::int32_t dt = 0;
    std::int32_t temp = 0;  // 0.01 degC
    std::int64_t off = 0;
    std::int64_t sens = 0;
    std::int32_t p = 0;  // 0.1 mbar
};
Ms5837FirstOrder ms5837_first_order(const Ms5837Prom& prom, std::uint32_t d1, std::uint32_t d2);

struct Ms5837Reading {
    double pressure_pa = 0;
    double temperature_c = 0;
};
// First order, then the second-order correction (p.12): what the sensor measured.
Ms5837Reading ms5837_compensate(const Ms5837Prom& prom, std::uint32_t d1, std::uint32_t d2);

class Ms5837 {
public:
    static constexpr std::uint8_t kAddress = 0x76;
    static constexpr std::uint8_t kReset = 0x1E;
    static constexpr std::uint8_t kAdcRead = 0x00;
    static constexpr std::uint8_t kPromRead = 0xA0;  // + 2 * word
    static constexpr std::uint8_t kConvertD1 = 0x40;  // + 2 * osr index
    static constexpr std::uint8_t kConvertD2 = 0x50;
    static constexpr std::uint8_t kVersion30Ba = 26;  // C0 bits 11..5 of an MS5837-30BA26

    // Oversampling ratio, as the datasheet's command index (256 = 0 .. 8192 = 5).
    enum class Osr : std::uint8_t { R256 = 0, R512, R1024, R2048, R4096, R8192 };
    // Parses 256, 512, ..., 8192; throws std::invalid_argument otherwise.
    static Osr osr_from(int ratio);
    // The datasheet's maximum conversion time (p.2; it says to wait the maximum).
    static Duration conversion_time(Osr osr);

    Ms5837(I2cBus& bus, Clock& clock, Osr osr) : bus_(bus), clock_(clock), osr_(osr) {}

    // Reset, wait for the PROM to load, read and check it. Throws HardwareError naming the
    // sensor when it does not answer, its CRC fails, or it is not a 30BA.
    void start();
    // One pressure and one temperature conversion (2 x conversion_time). Throws HardwareError
    // when a conversion reads 0 (the chip's answer to an unfinished one) or the bus fails.
    Ms5837Reading read();
    const Ms5837Prom& prom() const { return prom_; }

private:
    std::uint32_t convert(std::uint8_t command);

    I2cBus& bus_;
    Clock& clock_;
    Osr osr_;
    Ms5837Prom prom_{};
    bool started_ = false;
};

}  // namespace tritonz::hardware
