#pragma once
// An MS5837 on a fake I2C bus, as the datasheet describes the chip: a command per write, an ADC
// read that gives 0 before its conversion has had the maximum conversion time (on the test's
// clock) or when read twice, a PROM of seven words.

#include <optional>
#include <string>
#include <vector>

#include "tritonz/hardware/ms5837.hpp"

namespace tritonz::hardware {

class FakeMs5837Bus final : public I2cBus {
public:
    explicit FakeMs5837Bus(const Clock& clock) : clock_(clock) {}

    Ms5837Prom prom{};
    std::uint32_t d1 = 0;  // raw pressure and temperature the next conversions give
    std::uint32_t d2 = 0;
    bool present = true;
    std::vector<std::uint8_t> commands;  // every command byte written, in order

    void write_registers(std::uint8_t address, std::uint8_t reg, const std::vector<std::uint8_t>& bytes) override {
        answer(address);
        if (!bytes.empty()) {
            throw HardwareError("MS5837 fake: a command carries no data");
        }
        commands.push_back(reg);
        conversion_.reset();
        if (reg == Ms5837::kReset) {
            reset_at_ = clock_.now();
        } else if ((reg & 0xE0) == Ms5837::kConvertD1 && (reg & 0x01) == 0 && ((reg >> 1) & 0x07) <= 5) {
            const auto osr = static_cast<Ms5837::Osr>((reg >> 1) & 0x07);
            conversion_ = Conversion{(reg & 0x10) != 0 ? d2 : d1, clock_.now() + Ms5837::conversion_time(osr)};
        }
    }

    std::vector<std::uint8_t> read_registers(std::uint8_t address, std::uint8_t reg, std::size_t count) override {
        answer(address);
        if (reg == Ms5837::kAdcRead && count == 3) {
            std::uint32_t v = 0;
            if (conversion_ && clock_.now() >= conversion_->done_at) {
                v = conversion_->value;
            }
            conversion_.reset();  // a second read gives 0
            return {static_cast<std::uint8_t>(v >> 16), static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v)};
        }
        const int word = (reg - Ms5837::kPromRead) / 2;
        if (count == 2 && reg >= Ms5837::kPromRead && (reg & 1) == 0 && word < 7) {
            // The PROM is loaded some time after a reset; before it reads garbage.
            const bool loaded = reset_at_ && clock_.now() >= *reset_at_ + std::chrono::milliseconds(10);
            const auto w = loaded ? prom[static_cast<std::size_t>(word)] : std::uint16_t{0xFFFF};
            return {static_cast<std::uint8_t>(w >> 8), static_cast<std::uint8_t>(w)};
        }
        throw HardwareError("MS5837 fake: no read of " + std::to_string(count) + " bytes after command " + hex_byte(reg));
    }

    std::uint8_t read_register(std::uint8_t address, std::uint8_t reg) override { return read_registers(address, reg, 1).at(0); }
    bool write_signal_safe(std::uint8_t, const std::uint8_t*, std::uint16_t) noexcept override { return false; }

private:
    struct Conversion {
        std::uint32_t value;
        TimePoint done_at;
    };
    void answer(std::uint8_t address) const {
        if (!present || address != Ms5837::kAddress) {
            throw HardwareError("I2C fake: no device answers at " + hex_byte(address));
        }
    }
    const Clock& clock_;
    std::optional<Conversion> conversion_;
    std::optional<TimePoint> reset_at_;
};

}  // namespace tritonz::hardware
