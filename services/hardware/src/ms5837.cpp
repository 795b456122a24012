#include "tritonz/hardware/ms5837.hpp"

#include <stdexcept>
#include <string>

#include "tritonz/hardware/hardware_error.hpp"

namespace tritonz::hardware {

namespace {
// The datasheet's example values come from flooring divisions of negative intermediates: `>>`
// on a signed integer does that (arithmetic shift, guaranteed since C++20); `/` would truncate
// and give 19.82 degC where the datasheet says 19.81.
constexpr std::int64_t floor_shift(std::int64_t v, int bits) { return v >> bits; }

std::string name() { return "MS5837 pressure sensor at " + hex_byte(Ms5837::kAddress); }
}  // namespace

std::uint8_t ms5837_crc4(const Ms5837Prom& prom) {
    std::array<std::uint16_t, 8> words{};
    for (std::size_t i = 0; i < prom.size(); ++i) {
        words[i] = prom[i];
    }
    words[0] &= 0x0FFF;  // the CRC itself counts as zero; words[7] is the datasheet's zero word
    std::uint16_t remainder = 0;
    for (std::size_t byte = 0; byte < 16; ++byte) {
        const std::uint16_t w = words[byte / 2];
        remainder ^= (byte % 2 == 1) ? (w & 0x00FF) : (w >> 8);
        for (int bit = 0; bit < 8; ++bit) {
            remainder = (remainder & 0x8000) != 0 ? static_cast<std::uint16_t>((remainder << 1) ^ 0x3000)
                                                  : static_cast<std::uint16_t>(remainder << 1);
        }
    }
    return static_cast<std::uint8_t>((remainder >> 12) & 0x0F);
}

Ms5837FirstOrder ms5837_first_order(const Ms5837Prom& prom, std::uint32_t d1, std::uint32_t d2) {
    Ms5837FirstOrder r;
    const std::int64_t dt = static_cast<std::int64_t>(d2) - (static_cast<std::int64_t>(prom[5]) << 8);
    r.dt = static_cast<std::int32_t>(dt);
    r.temp = static_cast<std::int32_t>(2000 + floor_shift(dt * prom[6], 23));
    r.off = (static_cast<std::int64_t>(prom[2]) << 16) + floor_shift(static_cast<std::int64_t>(prom[4]) * dt, 7);
    r.sens = (static_cast<std::int64_t>(prom[1]) << 15) + floor_shift(static_cast<std::int64_t>(prom[3]) * dt, 8);
    r.p = static_cast<std::int32_t>(floor_shift(floor_shift(static_cast<std::int64_t>(d1) * r.sens, 21) - r.off, 13));
    return r;
}

Ms5837Reading ms5837_compensate(const Ms5837Prom& prom, std::uint32_t d1, std::uint32_t d2) {
    const auto first = ms5837_first_order(prom, d1, d2);
    const std::int64_t dt2 = static_cast<std::int64_t>(first.dt) * first.dt;
    const std::int64_t from20 = static_cast<std::int64_t>(first.temp - 2000) * (first.temp - 2000);
    std::int64_t ti = 0;
    std::int64_t offi = 0;
    std::int64_t sensi = 0;
    // Integer thresholds: (TEMP / 100) < -15 with C's truncating division would skip the very
    // low branch for -15.50 degC.
    if (first.temp < 2000) {
        ti = floor_shift(3 * dt2, 33);
        offi = floor_shift(3 * from20, 1);
        sensi = floor_shift(5 * from20, 3);
        if (first.temp < -1500) {
            const std::int64_t from_minus15 = static_cast<std::int64_t>(first.temp + 1500) * (first.temp + 1500);
            offi += 7 * from_minus15;
            sensi += 4 * from_minus15;
        }
    } else {
        ti = floor_shift(2 * dt2, 37);
        offi = floor_shift(from20, 4);
    }
    const std::int64_t off2 = first.off - offi;
    const std::int64_t sens2 = first.sens - sensi;
    const std::int64_t p2 = floor_shift(floor_shift(static_cast<std::int64_t>(d1) * sens2, 21) - off2, 13);  // 0.1 mbar
    Ms5837Reading r;
    r.pressure_pa = static_cast<double>(p2) * 10.0;
    r.temperature_c = static_cast<double>(first.temp - ti) / 100.0;
    return r;
}

Ms5837::Osr Ms5837::osr_from(int ratio) {
    for (int i = 0, r = 256; i <= 5; ++i, r *= 2) {
        if (r == ratio) {
            return static_cast<Osr>(i);
        }
    }
    throw std::invalid_argument("MS5837 oversampling ratio " + std::to_string(ratio) +
                                " is not one of 256, 512, 1024, 2048, 4096, 8192");
}

Duration Ms5837::conversion_time(Osr osr) {
    // Microseconds, REV C2 p.2, maximum column.
    constexpr std::array<int, 6> kMaxUs{600, 1170, 2280, 4540, 9040, 18080};
    return std::chrono::microseconds(kMaxUs[static_cast<std::size_t>(osr)]);
}

void Ms5837::start() {
    started_ = false;
    bus_.write_registers(kAddress, kReset, {});
    // The datasheet gives no reload time; 10 ms is what Blue Robotics' driver waits.
    clock_.sleep_until(clock_.now() + std::chrono::milliseconds(10));
    for (std::size_t i = 0; i < prom_.size(); ++i) {
        const auto w = bus_.read_registers(kAddress, static_cast<std::uint8_t>(kPromRead + 2 * i), 2);
        prom_[i] = static_cast<std::uint16_t>((w.at(0) << 8) | w.at(1));
    }
    const auto stored = static_cast<std::uint8_t>(prom_[0] >> 12);
    const auto computed = ms5837_crc4(prom_);
    if (stored != computed) {
        throw HardwareError(name() + ": calibration PROM fails its CRC (stored " + std::to_string(stored) + ", computed " +
                            std::to_string(computed) + ")");
    }
    const int version = (prom_[0] >> 5) & 0x7F;
    if (version != kVersion30Ba) {
        throw HardwareError(name() + ": PROM says product version " + std::to_string(version) + ", not an MS5837-30BA (" +
                            std::to_string(kVersion30Ba) + ")");
    }
    started_ = true;
}

std::uint32_t Ms5837::convert(std::uint8_t command) {
    bus_.write_registers(kAddress, static_cast<std::uint8_t>(command + 2 * static_cast<int>(osr_)), {});
    clock_.sleep_until(clock_.now() + conversion_time(osr_));
    const auto v = bus_.read_registers(kAddress, kAdcRead, 3);
    const std::uint32_t value = (static_cast<std::uint32_t>(v.at(0)) << 16) | (v.at(1) << 8) | v.at(2);
    if (value == 0) {
        throw HardwareError(name() + ": a conversion read 0 (not finished, or the sensor was reset)");
    }
    return value;
}

Ms5837Reading Ms5837::read() {
    if (!started_) {
        throw HardwareError(name() + ": read before its PROM was read");
    }
    const auto d1 = convert(kConvertD1);
    const auto d2 = convert(kConvertD2);
    return ms5837_compensate(prom_, d1, d2);
}

}  // namespace tritonz::hardware
