#include "tritonz/hardware/bno055.hpp"

#include <stdexcept>
#include <string>

#include "tritonz/hardware/hardware_error.hpp"

namespace tritonz::hardware {

namespace {
constexpr double kLsbPerDegree = 16.0;  // Euler angles and deg/s alike (tables 3-22, 3-29)

std::int16_t le16(const std::vector<std::uint8_t>& b, std::size_t at) {
    return static_cast<std::int16_t>(b.at(at) | (b.at(at + 1) << 8));
}
}  // namespace

std::pair<std::uint8_t, std::uint8_t> Bno055::placement(int p) {
    // Datasheet rev 1.8 section 3.4, the placement table.
    constexpr std::array<std::pair<std::uint8_t, std::uint8_t>, 8> kPlacements{{
        {0x21, 0x04}, {0x24, 0x00}, {0x24, 0x06}, {0x21, 0x02}, {0x24, 0x03}, {0x21, 0x01}, {0x21, 0x07}, {0x24, 0x05},
    }};
    if (p < 0 || p >= static_cast<int>(kPlacements.size())) {
        throw std::invalid_argument("BNO055 placement P" + std::to_string(p) + " does not exist (P0..P7)");
    }
    return kPlacements[static_cast<std::size_t>(p)];
}

Bno055::Calibration Bno055::calibration_from(std::uint8_t c) {
    return {(c >> 6) & 0x03, (c >> 4) & 0x03, (c >> 2) & 0x03, c & 0x03};
}

void Bno055::wait(Duration d) { clock_.sleep_until(clock_.now() + d); }

void Bno055::write(std::uint8_t reg, std::uint8_t value) { bus_.write_registers(address_, reg, {value}); }

void Bno055::write_checked(std::uint8_t reg, std::uint8_t value, const char* what) {
    write(reg, value);
    const auto back = bus_.read_register(address_, reg);
    if (back != value) {
        throw HardwareError("BNO055 at " + hex_byte(address_) + ": " + what + " reads " + hex_byte(back) + " after writing " +
                            hex_byte(value));
    }
}

void Bno055::start() {
    started_ = false;
    const std::string chip = "BNO055 at " + hex_byte(address_);
    wait(setup_.boot);
    // It does not acknowledge while it boots.
    const auto until = clock_.now() + setup_.boot_timeout;
    std::string last = "no answer";
    for (;;) {
        try {
            const auto id = bus_.read_register(address_, kChipId);
            if (id == kChipIdValue) {
                break;
            }
            last = "CHIP_ID reads " + hex_byte(id) + ", not " + hex_byte(kChipIdValue);
        } catch (const HardwareError& e) {
            last = e.what();
        }
        if (clock_.now() >= until) {
            throw HardwareError(chip + ": not found (" + last + ")");
        }
        wait(std::chrono::milliseconds(10));
    }
    write(kPageId, 0);
    write(kOprMode, static_cast<std::uint8_t>(Mode::Config));  // writable registers change only here
    wait(setup_.to_config);
    write_checked(kPwrMode, 0x00, "PWR_MODE");
    write_checked(kUnitSel, kUnits, "UNIT_SEL");
    write_checked(kAxisMapConfig, setup_.axis_map_config, "AXIS_MAP_CONFIG");
    write_checked(kAxisMapSign, setup_.axis_map_sign, "AXIS_MAP_SIGN");
    const auto self_test = bus_.read_register(address_, kSelfTest);
    const std::uint8_t needed = setup_.mode == Mode::Ndof ? 0x0F : 0x0D;  // IMU mode does without the magnetometer
    if ((self_test & needed) != needed) {
        throw HardwareError(chip + ": power-on self test failed (ST_RESULT " + hex_byte(self_test) +
                            ": bit 0 accelerometer, 1 magnetometer, 2 gyroscope, 3 MCU)");
    }
    write(kOprMode, static_cast<std::uint8_t>(setup_.mode));
    wait(setup_.to_fusion);
    const auto fusion_until = clock_.now() + std::chrono::milliseconds(500);
    for (;;) {
        const auto status = bus_.read_registers(address_, kSysStatus, 2);
        if (status.at(0) == kSysStatusFusionRunning) {
            break;
        }
        if (status.at(0) == kSysStatusError || clock_.now() >= fusion_until) {
            throw HardwareError(chip + ": fusion did not start (SYS_STATUS " + std::to_string(status.at(0)) + ", SYS_ERR " +
                                std::to_string(status.at(1)) + ")");
        }
        wait(std::chrono::milliseconds(10));
    }
    started_ = true;
}

Bno055::Reading Bno055::read() {
    const std::string chip = "BNO055 at " + hex_byte(address_);
    if (!started_) {
        throw HardwareError(chip + ": read before it was started");
    }
    // One burst each: the chip keeps a multi-byte value's bytes from one sample only within a burst.
    const auto motion = bus_.read_registers(address_, kGyroData, 12);
    const auto status = bus_.read_registers(address_, kCalibStat, 6);  // 0x35 .. 0x3A
    const auto sys_status = status.at(kSysStatus - kCalibStat);
    if (sys_status != kSysStatusFusionRunning) {
        started_ = false;
        throw HardwareError(chip + ": fusion is not running (SYS_STATUS " + std::to_string(sys_status) + ", SYS_ERR " +
                            std::to_string(status.at(kSysErr - kCalibStat)) + ")");
    }
    Reading r;
    for (std::size_t axis = 0; axis < 3; ++axis) {
        r.rate_dps[axis] = le16(motion, 2 * axis) / kLsbPerDegree;
    }
    r.heading_deg = le16(motion, 6) / kLsbPerDegree;
    r.roll_deg = le16(motion, 8) / kLsbPerDegree;
    r.pitch_deg = le16(motion, 10) / kLsbPerDegree;
    r.calibration = calibration_from(status.at(0));
    return r;
}

}  // namespace tritonz::hardware
