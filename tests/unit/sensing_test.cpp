// Sensing's logic: DHT11 frames from synthesised and recorded edge sequences, the ADS1115 against
// a fake bus, and debouncing, hysteresis and validity on the fake clock.
#include <gtest/gtest.h>

#include <map>

#include "tritonz/hardware/ads1115.hpp"
#include "tritonz/hardware/hardware_error.hpp"
#include "tritonz/sensing/dht11.hpp"
#include "tritonz/sensing/monitors.hpp"
#include "tritonz/sensing/sensor_backend.hpp"

namespace tritonz::sensing {
namespace {

using namespace std::chrono_literals;
using hardware::Edge;

std::vector<Edge> frame(std::uint8_t h, std::uint8_t hd, std::uint8_t t, std::uint8_t td) {
    const std::uint8_t b[5] = {h, hd, t, td, static_cast<std::uint8_t>(h + hd + t + td)};
    return dht11_edges(b);
}

TEST(Dht11, DecodesAGoodFrame) {
    const auto r = decode_dht11(frame(45, 0, 23, 4));
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_DOUBLE_EQ(r.humidity_pct, 45.0);
    EXPECT_DOUBLE_EQ(r.temperature_c, 23.4);
}

TEST(Dht11, DecodesBelowZeroAsNewerSensorsSendIt) {
    const auto r = decode_dht11(frame(60, 0, 3, 0x80 | 5));
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_DOUBLE_EQ(r.temperature_c, -3.5);
}

TEST(Dht11, IgnoresTheHostReleaseEdgeBeforeTheAnswer) {
    auto e = frame(50, 0, 20, 0);
    e.insert(e.begin(), Edge{-30'000, true});  // the line rising when the host lets go
    EXPECT_TRUE(decode_dht11(e).ok());
}

TEST(Dht11, DecodesAFrameWithTheTimingSpreadOfARealSensor) {
    // Not a recording (no sensor on this machine): pulse widths spread across the DHT11
    // datasheet's tolerances, 0-bit highs 23-29 us, 1-bit highs 68-74 us, lows 50-55 us.
    const std::uint8_t bytes[5] = {52, 0, 21, 0, 73};
    std::vector<Edge> e;
    std::int64_t t = 0;
    const auto pulse = [&](std::int64_t low_us, std::int64_t high_us) {
        e.push_back({t, false});
        t += low_us * 1000;
        e.push_back({t, true});
        t += high_us * 1000;
    };
    pulse(80, 81);  // response
    for (int b = 0; b < 40; ++b) {
        const bool one = ((bytes[b / 8] >> (7 - b % 8)) & 1) != 0;
        pulse(50 + (b * 7) % 6, (one ? 68 : 23) + (b * 5) % 7);
    }
    e.push_back({t, false});
    const auto r = decode_dht11(e);
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_DOUBLE_EQ(r.humidity_pct, 52.0);
    EXPECT_DOUBLE_EQ(r.temperature_c, 21.0);
}

TEST(Dht11, BadChecksum) {
    const std::uint8_t b[5] = {45, 0, 23, 4, 99};
    const auto r = decode_dht11(dht11_edges(b));
    EXPECT_EQ(r.error, Dht11Reading::Error::Checksum);
    EXPECT_NE(r.detail.find("checksum"), std::string::npos);
}

TEST(Dht11, MissingEdges) {
    auto e = frame(45, 0, 23, 4);
    e.erase(e.begin() + 30, e.begin() + 40);  // five bits lost
    EXPECT_EQ(decode_dht11(e).error, Dht11Reading::Error::MissingEdges);
}

TEST(Dht11, NoAnswerIsATimeout) {
    EXPECT_EQ(decode_dht11({}).error, Dht11Reading::Error::Timeout);
    EXPECT_EQ(decode_dht11({{0, true}}).error, Dht11Reading::Error::Timeout);
}

TEST(Dht11, AStretchedPulseIsNotABit) {
    auto e = frame(45, 0, 23, 4);
    for (std::size_t i = 20; i < e.size(); ++i) {
        e[i].t_ns += 500'000;  // one high held 500 us: noise, not a DHT11 bit
    }
    EXPECT_EQ(decode_dht11(e).error, Dht11Reading::Error::MissingEdges);
}

TEST(Dht11, ValuesOutsideTheSensorsRange) {
    EXPECT_EQ(decode_dht11(frame(150, 0, 23, 0)).error, Dht11Reading::Error::OutOfRange);
    EXPECT_EQ(decode_dht11(frame(40, 0, 99, 0)).error, Dht11Reading::Error::OutOfRange);
}

// An ADS1115's two registers that matter: config (writes start a conversion of the selected
// input) and the conversion result, read as two bytes most significant first.
class FakeAds1115 final : public hardware::I2cBus {
public:
    std::map<int, std::int16_t> input_codes;  // MUX value -> code the conversion gives
    bool answers = true;
    int conversions = 0;
    void write_registers(std::uint8_t, std::uint8_t reg, const std::vector<std::uint8_t>& bytes) override {
        if (!answers) throw hardware::HardwareError("I2C fake: no ACK from 0x48");
        if (reg == hardware::Ads1115::kConfig) {
            config_ = static_cast<std::uint16_t>((bytes.at(0) << 8) | bytes.at(1));
            result_ = input_codes[(config_ >> 12) & 7];
            ++conversions;
        }
    }
    std::uint8_t read_register(std::uint8_t, std::uint8_t) override { return 0; }
    std::vector<std::uint8_t> read_registers(std::uint8_t, std::uint8_t reg, std::size_t) override {
        if (!answers) throw hardware::HardwareError("I2C fake: no ACK from 0x48");
        const std::uint16_t v = reg == hardware::Ads1115::kConfig ? static_cast<std::uint16_t>(config_ | 0x8000)
                                                                   : static_cast<std::uint16_t>(result_);
        return {static_cast<std::uint8_t>(v >> 8), static_cast<std::uint8_t>(v & 0xFF)};
    }
    bool write_signal_safe(std::uint8_t, const std::uint8_t*, std::uint16_t) noexcept override { return false; }
    std::uint16_t config_ = 0;
    std::int16_t result_ = 0;
};

TEST(Ads1115, ConfigWordSelectsInputGainAndSingleShot) {
    // OS start, AIN0 single-ended (MUX 100), +-4.096 V (PGA 001), single shot, 128 SPS, no comparator.
    EXPECT_EQ(hardware::Ads1115::config_word(hardware::Ads1115::Input::Ain0, 4.096), 0xC383);
    EXPECT_EQ(hardware::Ads1115::config_word(hardware::Ads1115::Input::Diff23, 0.256), 0xBB83);
    EXPECT_THROW(hardware::Ads1115::config_word(hardware::Ads1115::Input::Ain0, 3.3), hardware::HardwareError);
}

TEST(Ads1115, BatteryVoltageAndCurrentThroughDividerAndShunt) {
    FakeAds1115 bus;
    bus.input_codes[4] = 9200;   // AIN0: 9200 * 4.096 / 32768 = 1.15 V at the divider
    bus.input_codes[3] = 19200;  // AIN2-AIN3: 19200 * 0.256 / 32768 = 150 mV after a x50 amplifier
    hardware::Ads1115 adc(bus, 0x48);
    AdcConfig c;  // divider 11, shunt 1 mOhm, amplifier 50
    const auto r = read_battery_adc(adc, c);
    ASSERT_TRUE(r.value) << r.error;
    EXPECT_NEAR(r.value->voltage_v, 1.15 * 11, 1e-3);
    EXPECT_NEAR(r.value->current_a, 0.15 / 50 / 0.001, 1e-3);
    EXPECT_EQ(bus.conversions, 2);
}

TEST(Ads1115, ARailReadingIsNoReading) {
    FakeAds1115 bus;
    bus.input_codes[4] = 32767;  // divider's top resistor open: the input floats to the rail
    hardware::Ads1115 adc(bus, 0x48);
    const auto r = read_battery_adc(adc, AdcConfig{});
    EXPECT_FALSE(r.value);
    EXPECT_NE(r.error.find("rail"), std::string::npos);
}

TEST(Ads1115, AChipThatDoesNotAnswerIsNoReading) {
    FakeAds1115 bus;
    bus.answers = false;
    hardware::Ads1115 adc(bus, 0x48);
    const auto r = read_battery_adc(adc, AdcConfig{});
    EXPECT_FALSE(r.value);
    EXPECT_NE(r.error.find("no ACK"), std::string::npos);
}

TEST(Environment, RetriesAtTheSensorsMinimumIntervalThenMarksInvalid) {
    EnvironmentMonitor m(EnvironmentParams{});  // every 2 s, retries 2, 1 s apart
    TimePoint t{0};
    ASSERT_TRUE(m.due(t));
    m.on_read({EnvironmentValue{22, 40}, {}}, t);
    EXPECT_TRUE(m.valid());
    EXPECT_FALSE(m.due(t + 1900ms));
    t += 2s;
    ASSERT_TRUE(m.due(t));
    EXPECT_FALSE(m.on_read({std::nullopt, "checksum"}, t).empty());  // first failure is logged
    EXPECT_TRUE(m.valid());      // a retry is coming
    EXPECT_FALSE(m.due(t + 900ms));
    EXPECT_TRUE(m.due(t + 1s));  // the retry, 1 s later
    t += 1s;
    EXPECT_TRUE(m.on_read({std::nullopt, "checksum"}, t).empty());  // bounded: not every failure
    t += 1s;
    m.on_read({std::nullopt, "timeout"}, t);
    EXPECT_FALSE(m.valid());  // third failure in a row: no stale value presented as fresh
    EXPECT_EQ(m.errors(), 3u);
    EXPECT_DOUBLE_EQ(m.value().temperature_c, 22);  // the last good one is kept, marked invalid
    t += 2s;
    m.on_read({EnvironmentValue{23, 41}, {}}, t);
    EXPECT_TRUE(m.valid());
}

BatteryParams battery_params() {
    BatteryParams p;  // 3 cells, low 25 %, critical 10 %, hysteresis 5 %, debounce 10 s
    return p;
}

TEST(Battery, RemainingFromTheCurveWithTheSagUnderLoadAddedBack) {
    BatteryMonitor m(battery_params());
    const auto curve = BatteryCurve::typical_lipo(3);
    m.on_read({BatteryValue{curve.voltage_at(60), 0.0}, {}}, TimePoint{0});
    EXPECT_NEAR(m.remaining_pct(), 60, 0.1);
    m.on_read({BatteryValue{curve.voltage_at(60) - 10 * 0.04, 10.0}, {}}, TimePoint{0});  // 10 A through 40 mOhm
    EXPECT_NEAR(m.remaining_pct(), 60, 0.1);
}

TEST(Battery, LowAfterTenSecondsUnderTheThresholdAndClearsOnlyAboveTheHysteresis) {
    BatteryMonitor m(battery_params());
    const auto curve = BatteryCurve::typical_lipo(3);
    const auto at = [&](double pct, TimePoint t) { m.on_read({BatteryValue{curve.voltage_at(pct), 0}, {}}, t); };
    TimePoint t{0};
    at(20, t);
    at(20, t + 9s);
    EXPECT_FALSE(m.low());
    at(40, t + 9500ms);  // a surge's recovery: the timer starts again
    at(20, t + 10s);
    at(20, t + 19s);
    EXPECT_FALSE(m.low());
    at(20, t + 20s);
    EXPECT_TRUE(m.low());
    EXPECT_FALSE(m.critical());
    at(27, t + 40s);  // above 25 but inside the hysteresis band
    at(27, t + 60s);
    EXPECT_TRUE(m.low());
    at(31, t + 61s);
    at(31, t + 71s);
    EXPECT_FALSE(m.low());
}

TEST(Battery, CriticalUnderItsOwnThreshold) {
    BatteryMonitor m(battery_params());
    const auto curve = BatteryCurve::typical_lipo(3);
    m.on_read({BatteryValue{curve.voltage_at(8), 0}, {}}, TimePoint{0});
    m.on_read({BatteryValue{curve.voltage_at(8), 0}, {}}, TimePoint{10s});
    EXPECT_TRUE(m.low());
    EXPECT_TRUE(m.critical());
}

TEST(Battery, NanOrImplausibleIsInvalidAndKeepsTheAlarm) {
    BatteryMonitor m(battery_params());
    const auto curve = BatteryCurve::typical_lipo(3);
    m.on_read({BatteryValue{curve.voltage_at(5), 0}, {}}, TimePoint{0});
    m.on_read({BatteryValue{curve.voltage_at(5), 0}, {}}, TimePoint{10s});
    ASSERT_TRUE(m.critical());
    EXPECT_FALSE(m.on_read({BatteryValue{std::nan(""), 0}, {}}, TimePoint{11s}).empty());
    EXPECT_FALSE(m.valid());
    EXPECT_TRUE(m.critical());  // a dead ADC does not clear a critical battery
    m.on_read({BatteryValue{75.0, 0}, {}}, TimePoint{12s});
    EXPECT_FALSE(m.valid());
    EXPECT_EQ(m.errors(), 2u);
}

TEST(Leak, DebouncedBothWays) {
    LeakMonitor m(LeakParams{});  // wet 0.5 s to count, dry 5 s to clear
    TimePoint t{0};
    m.on_probe({true, {}}, t);
    m.on_probe({true, {}}, t + 400ms);
    EXPECT_FALSE(m.detected());
    m.on_probe({false, {}}, t + 450ms);  // a splash
    m.on_probe({true, {}}, t + 500ms);
    m.on_probe({true, {}}, t + 999ms);
    EXPECT_FALSE(m.detected());
    m.on_probe({true, {}}, t + 1000ms);
    EXPECT_TRUE(m.detected());
    m.on_probe({false, {}}, t + 2s);
    m.on_probe({false, {}}, t + 6900ms);
    EXPECT_TRUE(m.detected());
    m.on_probe({false, {}}, t + 7s);
    EXPECT_FALSE(m.detected());
}

TEST(Leak, AnUnreadableProbeIsInvalidNotDry) {
    LeakMonitor m(LeakParams{});
    m.on_probe({true, {}}, TimePoint{0});
    m.on_probe({true, {}}, TimePoint{1s});
    ASSERT_TRUE(m.detected());
    m.on_probe({std::nullopt, "cannot read gpiochip0 line 17"}, TimePoint{2s});
    EXPECT_FALSE(m.valid());
    EXPECT_TRUE(m.detected());
}

TEST(Leak, HumidityRiseIsAnEarlyWarning) {
    LeakMonitor m(LeakParams{});  // 8 % within 60 s
    TimePoint t{0};
    for (int i = 0; i <= 30; ++i) {
        m.on_humidity(45 + 0.1 * i, t + std::chrono::seconds(2 * i));  // slow drift: 3 % a minute
    }
    EXPECT_FALSE(m.humidity_warning());
    m.on_humidity(55, t + 62s);
    EXPECT_TRUE(m.humidity_warning());
    EXPECT_FALSE(m.detected());  // a warning, not a leak
}

TEST(SimBackend, AStaleSampleIsNoReading) {
    FakeClock clock;
    SimSensorBackend b(clock);
    EXPECT_FALSE(b.read_battery().value);
    b.feed({12.4, 2.0, 25, 45, false});
    EXPECT_TRUE(b.read_battery().value);
    clock.set(TimePoint{1500ms});
    EXPECT_FALSE(b.read_leak_probe().value);
}

TEST(SensingConfig, TheDht11AndTheProbeNeedTheirOwnLines) {
    const auto c = ConfigSection::from_string("gpio: {dht11_line: 4, leak_line: 4}\n");
    EXPECT_THROW(load_backend_config(c), ConfigError);
}

}  // namespace
}  // namespace tritonz::sensing
