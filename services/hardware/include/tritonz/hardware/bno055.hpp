#pragma once
// The Bosch BNO055 absolute-orientation IMU on I2C, in a fusion mode: fused heading, roll and
// pitch, rotation rates, and its calibration status (datasheet BST-BNO055-DS000-14 rev 1.4;
// register addresses and bit positions as in Bosch's bno055.h where the datasheet pages lack them).

#include <array>
#include <cstdint>
#include <utility>

#include "tritonz/common/clock.hpp"
#include "tritonz/hardware/i2c_bus.hpp"

namespace tritonz::hardware {

class Bno055 {
public:
    static constexpr std::uint8_t kAddressComLow = 0x28;   // COM3 tied low (most breakouts)
    static constexpr std::uint8_t kAddressComHigh = 0x29;  // the datasheet's default
    static constexpr std::uint8_t kChipIdValue = 0xA0;

    // Page 0 registers.
    static constexpr std::uint8_t kChipId = 0x00;
    static constexpr std::uint8_t kPageId = 0x07;
    static constexpr std::uint8_t kGyroData = 0x14;    // x, y, z: int16 little-endian, 16 LSB per deg/s
    static constexpr std::uint8_t kEulerData = 0x1A;   // heading, roll, pitch: int16 little-endian, 16 LSB per degree
    static constexpr std::uint8_t kCalibStat = 0x35;   // sys 7:6, gyro 5:4, accel 3:2, mag 1:0
    static constexpr std::uint8_t kSelfTest = 0x36;    // bit 0 accel, 1 mag, 2 gyro, 3 MCU: 1 passed
    static constexpr std::uint8_t kSysStatus = 0x39;
    static constexpr std::uint8_t kSysErr = 0x3A;
    static constexpr std::uint8_t kUnitSel = 0x3B;
    static constexpr std::uint8_t kOprMode = 0x3D;
    static constexpr std::uint8_t kPwrMode = 0x3E;
    static constexpr std::uint8_t kSysTrigger = 0x3F;
    static constexpr std::uint8_t kAxisMapConfig = 0x41;
    static constexpr std::uint8_t kAxisMapSign = 0x42;

    static constexpr std::uint8_t kSysStatusFusionRunning = 5;
    static constexpr std::uint8_t kSysStatusError = 1;
    // UNIT_SEL: m/s^2, deg/s, degrees, degC, Windows orientation (the register map and the
    // register description disagree on its reset value, so it is always written).
    static constexpr std::uint8_t kUnits = 0x00;

    enum class Mode : std::uint8_t { Config = 0x00, Imu = 0x08, Ndof = 0x0C };

    struct Setup {
        Mode mode = Mode::Ndof;  // Imu: no magnetometer, heading relative to where it started
        // Mounting, as the datasheet's placements P0..P7 (section 3.4): AXIS_MAP_CONFIG, _SIGN.
        std::uint8_t axis_map_config = 0x24;
        std::uint8_t axis_map_sign = 0x00;
        // Power-on reset to CONFIG mode: 650 ms (datasheet table 0-2, as quoted by Bosch's users).
        Duration boot = std::chrono::milliseconds(650);
        Duration boot_timeout = std::chrono::seconds(1);  // then CHIP_ID is polled this long
        Duration to_config = std::chrono::milliseconds(19);  // table 3-6
        Duration to_fusion = std::chrono::milliseconds(7);   // table 3-6; Bosch's driver waits 600
    };
    // AXIS_MAP_CONFIG and AXIS_MAP_SIGN for placement P0..P7; throws std::invalid_argument.
    static std::pair<std::uint8_t, std::uint8_t> placement(int p);

    struct Calibration {
        int system = 0;  // each 0 (not calibrated) .. 3 (fully)
        int gyro = 0;
        int accel = 0;
        int mag = 0;
    };
    static Calibration calibration_from(std::uint8_t calib_stat);

    struct Reading {
        double heading_deg = 0;  // 0..360, clockwise seen from above
        double roll_deg = 0;
        double pitch_deg = 0;
        std::array<double, 3> rate_dps{};  // gyro x, y, z (after the axis remap)
        Calibration calibration;
    };

    Bno055(I2cBus& bus, Clock& clock, std::uint8_t address, Setup setup)
        : bus_(bus), clock_(clock), address_(address), setup_(setup) {}

    // From power-on or any state: waits for the chip, resets it to CONFIG mode, sets units and
    // the axis remap and reads them back, then enters the fusion mode and checks it runs.
    // Throws HardwareError naming the chip and the step.
    void start();
    // One burst of rates and angles, and the status: throws HardwareError when the bus fails
    // or fusion is no longer running (the chip reset, or reports a system error).
    Reading read();
    // False before start() and after a read found fusion stopped.
    bool started() const { return started_; }
    std::uint8_t address() const { return address_; }

private:
    void write(std::uint8_t reg, std::uint8_t value);
    void write_checked(std::uint8_t reg, std::uint8_t value, const char* what);
    void wait(Duration d);

    I2cBus& bus_;
    Clock& clock_;
    std::uint8_t address_;
    Setup setup_;
    bool started_ = false;
};

}  // namespace tritonz::hardware
