#pragma once
// A BNO055 on a fake I2C bus with the chip's rules that a driver can get wrong: no answer while
// it boots, writable registers changed only in CONFIG mode, output registers zero outside a
// fusion mode, fusion running only after the mode switch time, RST_SYS starting it all over.

#include <array>
#include <cmath>
#include <optional>
#include <string>

#include "tritonz/hardware/bno055.hpp"

namespace tritonz::hardware {

class FakeBno055Bus final : public I2cBus {
public:
    static constexpr std::uint8_t kAddress = Bno055::kAddressComLow;

    explicit FakeBno055Bus(const Clock& clock) : clock_(clock) { power_on(); }

    bool present = true;
    std::uint8_t self_test = 0x0F;
    std::array<std::uint8_t, 128> regs{};

    void power_on() {
        regs.fill(0);
        regs[Bno055::kChipId] = Bno055::kChipIdValue;
        regs[Bno055::kUnitSel] = 0x80;  // the register map's reset value: Android orientation
        regs[Bno055::kAxisMapConfig] = 0x24;
        booted_at_ = clock_.now() + std::chrono::milliseconds(650);
        fusion_at_.reset();
    }
    // What the sensors would give now, in the configured units (the fake ignores the remap).
    void set_orientation(double heading_deg, double roll_deg, double pitch_deg, std::array<double, 3> rate_dps = {}) {
        put(Bno055::kEulerData, heading_deg);
        put(Bno055::kEulerData + 2, roll_deg);
        put(Bno055::kEulerData + 4, pitch_deg);
        for (std::size_t i = 0; i < 3; ++i) {
            put(static_cast<std::uint8_t>(Bno055::kGyroData + 2 * i), rate_dps[i]);
        }
    }
    std::uint8_t mode() const { return regs[Bno055::kOprMode] & 0x0F; }

    void write_registers(std::uint8_t address, std::uint8_t reg, const std::vector<std::uint8_t>& bytes) override {
        answer(address);
        for (std::size_t i = 0; i < bytes.size(); ++i) {
            write_one(static_cast<std::uint8_t>(reg + i), bytes[i]);
        }
    }
    std::uint8_t read_register(std::uint8_t address, std::uint8_t reg) override {
        answer(address);
        return value_of(reg);
    }
    std::vector<std::uint8_t> read_registers(std::uint8_t address, std::uint8_t reg, std::size_t count) override {
        answer(address);
        std::vector<std::uint8_t> out;
        for (std::size_t i = 0; i < count; ++i) {
            out.push_back(value_of(static_cast<std::uint8_t>(reg + i)));
        }
        return out;
    }
    bool write_signal_safe(std::uint8_t, const std::uint8_t*, std::uint16_t) noexcept override { return false; }

private:
    void answer(std::uint8_t address) const {
        if (!present || address != kAddress || clock_.now() < booted_at_) {
            throw HardwareError("I2C fake: no acknowledgement from " + hex_byte(address));
        }
    }
    bool fusion_running() const { return fusion_at_ && clock_.now() >= *fusion_at_; }
    std::uint8_t value_of(std::uint8_t reg) const {
        if (reg == Bno055::kSysStatus) {
            return fusion_running() ? Bno055::kSysStatusFusionRunning : 0;  // 0: idle
        }
        if (reg == Bno055::kSelfTest) {
            return self_test;
        }
        if (reg >= Bno055::kGyroData && reg < Bno055::kEulerData + 6 && !fusion_running()) {
            return 0;  // output data is reset in CONFIG mode
        }
        return regs[reg & 0x7F];
    }
    void write_one(std::uint8_t reg, std::uint8_t value) {
        if (reg == Bno055::kSysTrigger && (value & 0x20) != 0) {
            power_on();
            return;
        }
        if (reg == Bno055::kOprMode) {
            regs[reg] = value;
            if ((value & 0x0F) == 0) {
                fusion_at_.reset();
            } else {
                fusion_at_ = clock_.now() + std::chrono::milliseconds(7);
            }
            return;
        }
        if (reg == Bno055::kPageId || mode() == 0) {
            regs[reg & 0x7F] = value;
        }
    }
    void put(std::uint8_t reg, double value) {
        const auto raw = static_cast<std::int16_t>(std::lround(value * 16.0));
        regs[reg] = static_cast<std::uint8_t>(raw & 0xFF);
        regs[reg + 1] = static_cast<std::uint8_t>((raw >> 8) & 0xFF);
    }
    const Clock& clock_;
    TimePoint booted_at_{0};
    std::optional<TimePoint> fusion_at_;
};

}  // namespace tritonz::hardware
