// The simulator's sensor model: what the sim backends of sensing and manipulation read.
#include <gtest/gtest.h>

#include "tritonz/sim/sensor_model.hpp"

namespace tritonz::sim {
namespace {

TEST(SimSensors, ThePacksLastAboutTheirFortyFiveMinutesAtCruisingThrust) {
    SensorModel m(SensorModelParams{});  // 4.4 Ah, 1.2 A idle, 2 A per thruster at full
    const std::vector<double> cruising(6, 0.5);
    double minutes = 0;
    while (m.charge_pct() > 0 && minutes < 120) {
        for (int i = 0; i < 600; ++i) m.step(0.1, cruising);
        minutes += 1;
    }
    EXPECT_GE(minutes, 40);  // the paper: about 45 min
    EXPECT_LE(minutes, 55);
}

TEST(SimSensors, VoltageFollowsChargeAndSagsUnderLoad) {
    SensorModel m(SensorModelParams{});
    m.step(0.01, std::vector<double>(6, 0.0));
    const double idle_v = m.battery_v();
    EXPECT_NEAR(idle_v, 12.6 - 1.2 * 0.04, 0.01);
    m.step(0.01, std::vector<double>(6, 1.0));
    EXPECT_NEAR(m.current_a(), 1.2 + 12.0, 1e-9);
    EXPECT_LT(m.battery_v(), idle_v - 0.4);  // 12 A more through 40 mOhm
    m.set_charge_pct(10);
    m.step(0.01, std::vector<double>(6, 0.0));
    EXPECT_LT(m.battery_v(), 11.2);
}

TEST(SimSensors, HullWarmsAboveTheWaterWithTheCurrentAndFloodingRaisesHumidity) {
    SensorModelParams p;
    SensorModel m(p);
    const double start = m.hull_temperature_c();
    EXPECT_NEAR(start, p.water_temperature_c + p.hull_rise_c_per_a * p.idle_current_a, 1e-9);
    for (int i = 0; i < 36000; ++i) m.step(0.1, std::vector<double>(6, 1.0));  // an hour flat out
    EXPECT_NEAR(m.hull_temperature_c(), p.water_temperature_c + p.hull_rise_c_per_a * 13.2, 0.5);
    EXPECT_DOUBLE_EQ(m.hull_humidity_pct(), p.hull_humidity_pct);
    m.set_flooding(true);
    EXPECT_TRUE(m.leak_probe_wet());
    for (int i = 0; i < 100; ++i) m.step(0.1, {});
    EXPECT_NEAR(m.hull_humidity_pct(), p.hull_humidity_pct + 10 * p.flooding_humidity_per_s, 1e-6);
}

TEST(SimSensors, TheServoMovesAtItsSpeedAndStopsOnAnObject) {
    SensorModel m(SensorModelParams{});  // 1100 closed, 1900 open, 0.6 s full travel
    EXPECT_DOUBLE_EQ(m.gripper_position(), 1.0);
    m.step(0.1, {});
    EXPECT_DOUBLE_EQ(m.gripper_position(), 1.0);  // no pulse yet: it stays
    m.set_gripper_pulse(1100);
    m.step(0.3, {});
    EXPECT_NEAR(m.gripper_position(), 0.5, 1e-9);
    m.set_gripper_object(0.4);
    m.step(0.3, {});
    EXPECT_DOUBLE_EQ(m.gripper_position(), 0.4);
    EXPECT_TRUE(m.gripper_contact());
    m.set_gripper_pulse(1900);
    m.step(0.1, {});
    EXPECT_FALSE(m.gripper_contact());
}

}  // namespace
}  // namespace tritonz::sim
