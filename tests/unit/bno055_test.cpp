// The BNO055's set-up and reads against a fake chip that keeps the datasheet's rules, on a fake clock.
#include <gtest/gtest.h>

#include "tritonz/hardware/bno055.hpp"
#include "tritonz/hardware/fake_bno055.hpp"

namespace tritonz::hardware {
namespace {

using namespace std::chrono_literals;

struct Chip {
    FakeClock clock;
    FakeBno055Bus bus{clock};
};

Bno055::Setup mounted_p6() {
    Bno055::Setup s;
    std::tie(s.axis_map_config, s.axis_map_sign) = Bno055::placement(6);
    return s;
}

TEST(Bno055, StartsFromPowerOnIntoFusionWithUnitsAndMountingSet) {
    Chip chip;
    Bno055 imu(chip.bus, chip.clock, FakeBno055Bus::kAddress, mounted_p6());
    imu.start();
    // It waited out the boot (the chip does not answer before), then set everything in CONFIG
    // mode: the fake ignores a write outside it, and the driver reads each one back.
    EXPECT_GE(chip.clock.now(), TimePoint{650ms});
    EXPECT_EQ(chip.bus.mode(), static_cast<std::uint8_t>(Bno055::Mode::Ndof));
    EXPECT_EQ(chip.bus.regs[Bno055::kUnitSel], 0x00);  // degrees, deg/s, not the reset value's Android signs
    EXPECT_EQ(chip.bus.regs[Bno055::kAxisMapConfig], 0x21);
    EXPECT_EQ(chip.bus.regs[Bno055::kAxisMapSign], 0x07);
    EXPECT_LT(chip.clock.now(), TimePoint{800ms});  // datasheet waits, not Bosch's driver's 600 ms extra
}

TEST(Bno055, ReadsAnglesRatesAndCalibrationInTheirUnits) {
    Chip chip;
    Bno055 imu(chip.bus, chip.clock, FakeBno055Bus::kAddress, Bno055::Setup{});
    imu.start();
    chip.bus.set_orientation(123.5, -10.25, 4.0625, {0.5, -1.0, 30.0});
    chip.bus.regs[Bno055::kCalibStat] = 0xE4;  // system 3, gyro 2, accel 1, mag 0
    const auto r = imu.read();
    EXPECT_DOUBLE_EQ(r.heading_deg, 123.5);
    EXPECT_DOUBLE_EQ(r.roll_deg, -10.25);
    EXPECT_DOUBLE_EQ(r.pitch_deg, 4.0625);
    EXPECT_EQ(r.rate_dps, (std::array<double, 3>{0.5, -1.0, 30.0}));
    EXPECT_EQ(r.calibration.system, 3);
    EXPECT_EQ(r.calibration.gyro, 2);
    EXPECT_EQ(r.calibration.accel, 1);
    EXPECT_EQ(r.calibration.mag, 0);
}

TEST(Bno055, AChipThatResetsWhileRunningIsAnErrorNotAZeroReading) {
    Chip chip;
    Bno055 imu(chip.bus, chip.clock, FakeBno055Bus::kAddress, Bno055::Setup{});
    imu.start();
    chip.bus.set_orientation(90.0, 0.0, 0.0);
    chip.bus.write_registers(FakeBno055Bus::kAddress, Bno055::kSysTrigger, {0x20});  // brown-out, watchdog
    chip.clock.advance(700ms);
    EXPECT_THROW(imu.read(), HardwareError);  // its outputs read 0: fusion is not running
    imu.start();  // and it comes back
    chip.bus.set_orientation(90.0, 0.0, 0.0);
    EXPECT_DOUBLE_EQ(imu.read().heading_deg, 90.0);
}

TEST(Bno055, NoChipOrAnotherChipIsNamedInTheError) {
    Chip chip;
    chip.bus.present = false;
    Bno055 imu(chip.bus, chip.clock, FakeBno055Bus::kAddress, Bno055::Setup{});
    try {
        imu.start();
        FAIL() << "started without a chip";
    } catch (const HardwareError& e) {
        EXPECT_NE(std::string(e.what()).find("BNO055 at 0x28: not found"), std::string::npos) << e.what();
    }
    Chip other;
    other.bus.regs[Bno055::kChipId] = 0x55;
    Bno055 wrong(other.bus, other.clock, FakeBno055Bus::kAddress, Bno055::Setup{});
    try {
        wrong.start();
        FAIL() << "started with another chip";
    } catch (const HardwareError& e) {
        EXPECT_NE(std::string(e.what()).find("CHIP_ID reads 0x55"), std::string::npos) << e.what();
    }
    EXPECT_THROW(Bno055(other.bus, other.clock, 0x29, Bno055::Setup{}).start(), HardwareError);  // the other address
}

TEST(Bno055, AFailedSelfTestIsRefusedExceptTheMagnetometerInImuMode) {
    Chip chip;
    chip.bus.self_test = 0x0D;  // magnetometer failed
    Bno055 ndof(chip.bus, chip.clock, FakeBno055Bus::kAddress, Bno055::Setup{});
    EXPECT_THROW(ndof.start(), HardwareError);
    Bno055::Setup imu_mode;
    imu_mode.mode = Bno055::Mode::Imu;
    Bno055 imu(chip.bus, chip.clock, FakeBno055Bus::kAddress, imu_mode);
    EXPECT_NO_THROW(imu.start());
    chip.bus.self_test = 0x0B;  // gyroscope failed
    EXPECT_THROW(imu.start(), HardwareError);
}

TEST(Bno055, PlacementsAreTheDatasheetsTable) {
    EXPECT_EQ(Bno055::placement(0), (std::pair<std::uint8_t, std::uint8_t>{0x21, 0x04}));
    EXPECT_EQ(Bno055::placement(1), (std::pair<std::uint8_t, std::uint8_t>{0x24, 0x00}));  // the default
    EXPECT_EQ(Bno055::placement(7), (std::pair<std::uint8_t, std::uint8_t>{0x24, 0x05}));
    EXPECT_THROW(Bno055::placement(8), std::invalid_argument);
}

}  // namespace
}  // namespace tritonz::hardware
