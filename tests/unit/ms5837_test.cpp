// The MS5837-30BA: the datasheet's worked example (REV C2 p.11), its CRC-4, each branch of the
// second-order compensation, and the driver's command sequence and timing against a fake chip.
#include <gtest/gtest.h>

#include "tritonz/hardware/fake_ms5837.hpp"
#include "tritonz/hardware/ms5837.hpp"

namespace tritonz::hardware {
namespace {

// C1..C6 are the datasheet example's. C0 is not given there: 0x9340 is a 30BA26's version bits
// (26 << 5) with the CRC-4 the datasheet's routine gives for these words (9), derived, not printed.
const Ms5837Prom kExample{0x9340, 34982, 36352, 20328, 22354, 26646, 26146};
constexpr std::uint32_t kD1 = 4958179;
constexpr std::uint32_t kD2 = 6815414;

TEST(Ms5837, FirstOrderIsTheDatasheetsWorkedExample) {
    const auto r = ms5837_first_order(kExample, kD1, kD2);
    EXPECT_EQ(r.dt, -5962);
    EXPECT_EQ(r.temp, 1981);  // 19.81 degC: floor division (truncation gives 1982)
    // The datasheet prints 2381326464: its own formula gives 2381323464 (a 3 and a 6 swapped),
    // and P comes out at its printed 39998 either way.
    EXPECT_EQ(r.off, 2381323464);
    EXPECT_EQ(r.sens, 1145816755);
    EXPECT_EQ(r.p, 39998);  // 3999.8 mbar
}

TEST(Ms5837, SecondOrderBelow20DegreesOnTheExample) {
    // Low-temperature branch: Ti 0, OFFi 541, SENSi 225, P2 still 39998.
    const auto r = ms5837_compensate(kExample, kD1, kD2);
    EXPECT_DOUBLE_EQ(r.pressure_pa, 399980.0);
    EXPECT_DOUBLE_EQ(r.temperature_c, 19.81);
}

// Expected values below are the datasheet's formulas evaluated separately (Python integers,
// floor division), not this implementation's output.
TEST(Ms5837, SecondOrderAbove20Degrees) {
    const std::uint32_t d2 = 26646u * 256u + 1'000'000u;  // dT 1e6: TEMP 5116
    EXPECT_EQ(ms5837_first_order(kExample, kD1, d2).temp, 5116);
    EXPECT_EQ(ms5837_first_order(kExample, kD1, d2).p, 41606);
    const auto r = ms5837_compensate(kExample, kD1, d2);
    EXPECT_DOUBLE_EQ(r.temperature_c, 51.02);  // Ti = 2 dT^2 / 2^37 = 14
    EXPECT_DOUBLE_EQ(r.pressure_pa, 416800.0);  // OFFi = (TEMP - 2000)^2 / 2^4 = 606841
}

TEST(Ms5837, SecondOrderBelowMinus15DegreesAddsTheVeryLowTerms) {
    // TEMP -15.50 degC: (TEMP / 100) < -15 with truncating division would skip the very-low
    // terms and give 38221 (0.1 mbar) instead of 38220.
    const std::uint32_t cold = 5682405;
    EXPECT_EQ(ms5837_first_order(kExample, kD1, cold).temp, -1550);
    const auto r = ms5837_compensate(kExample, kD1, cold);
    EXPECT_DOUBLE_EQ(r.pressure_pa, 382200.0);
    EXPECT_DOUBLE_EQ(r.temperature_c, -20.03);  // Ti = 3 dT^2 / 2^33 = 453
    // Just above -15 degC: only the low-temperature terms.
    const auto mild = ms5837_compensate(kExample, kD1, 5714488);
    EXPECT_DOUBLE_EQ(mild.pressure_pa, 382710.0);
    EXPECT_DOUBLE_EQ(mild.temperature_c, -18.77);
}

TEST(Ms5837, Crc4CoversEveryWordButItsOwnBits) {
    EXPECT_EQ(ms5837_crc4(kExample), 9);
    auto other_crc = kExample;
    other_crc[0] = 0x0340;  // the CRC bits are not part of what is checked
    EXPECT_EQ(ms5837_crc4(other_crc), 9);
    for (std::size_t word = 0; word < kExample.size(); ++word) {
        auto flipped = kExample;
        flipped[word] ^= 0x0010;
        EXPECT_NE(ms5837_crc4(flipped), 9) << "word " << word;
    }
}

TEST(Ms5837, OversamplingRatiosAndTheirWaits) {
    EXPECT_EQ(Ms5837::osr_from(4096), Ms5837::Osr::R4096);
    EXPECT_EQ(Ms5837::osr_from(256), Ms5837::Osr::R256);
    EXPECT_THROW(Ms5837::osr_from(1000), std::invalid_argument);
    EXPECT_EQ(Ms5837::conversion_time(Ms5837::Osr::R4096), std::chrono::microseconds(9040));
    EXPECT_EQ(Ms5837::conversion_time(Ms5837::Osr::R8192), std::chrono::microseconds(18080));
}

struct Chip {
    FakeClock clock;
    FakeMs5837Bus bus{clock};
    Chip() {
        bus.prom = kExample;
        bus.d1 = kD1;
        bus.d2 = kD2;
    }
};

TEST(Ms5837, ResetsReadsThePromAndConvertsAtTheChosenRatio) {
    Chip chip;
    Ms5837 sensor(chip.bus, chip.clock, Ms5837::Osr::R4096);
    sensor.start();
    EXPECT_EQ(sensor.prom(), kExample);
    const auto before = chip.clock.now();
    const auto r = sensor.read();
    EXPECT_DOUBLE_EQ(r.pressure_pa, 399980.0);
    EXPECT_DOUBLE_EQ(r.temperature_c, 19.81);
    // Reset, then D1 and D2 at OSR 4096, each given its maximum conversion time.
    EXPECT_EQ(chip.bus.commands, (std::vector<std::uint8_t>{0x1E, 0x48, 0x58}));
    EXPECT_EQ(chip.clock.now() - before, 2 * Ms5837::conversion_time(Ms5837::Osr::R4096));
}

TEST(Ms5837, APromThatFailsItsCrcIsRefused) {
    Chip chip;
    chip.bus.prom[3] ^= 0x0100;
    Ms5837 sensor(chip.bus, chip.clock, Ms5837::Osr::R1024);
    try {
        sensor.start();
        FAIL() << "started with a corrupt PROM";
    } catch (const HardwareError& e) {
        EXPECT_NE(std::string(e.what()).find("fails its CRC"), std::string::npos) << e.what();
    }
    EXPECT_THROW(sensor.read(), HardwareError);  // never read with a PROM it refused
}

TEST(Ms5837, ARangeThatIsNotA30BaIsRefused) {
    Chip chip;
    Ms5837Prom bar02 = kExample;
    bar02[0] = static_cast<std::uint16_t>(21 << 5);  // MS5837-02BA21: other formulas, other units
    bar02[0] = static_cast<std::uint16_t>(bar02[0] | (ms5837_crc4(bar02) << 12));
    chip.bus.prom = bar02;
    Ms5837 sensor(chip.bus, chip.clock, Ms5837::Osr::R1024);
    EXPECT_THROW(sensor.start(), HardwareError);
}

TEST(Ms5837, AMissingSensorOrAnUnfinishedConversionIsAnError) {
    Chip chip;
    chip.bus.present = false;
    Ms5837 absent(chip.bus, chip.clock, Ms5837::Osr::R1024);
    EXPECT_THROW(absent.start(), HardwareError);

    chip.bus.present = true;
    Ms5837 sensor(chip.bus, chip.clock, Ms5837::Osr::R1024);
    sensor.start();
    chip.bus.d1 = 0;  // what the chip gives for a conversion interrupted by a reset
    EXPECT_THROW(sensor.read(), HardwareError);
}

}  // namespace
}  // namespace tritonz::hardware
