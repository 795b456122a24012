// Propulsion's safety actions against a fake clock: each condition's debounce and action, the
// strongest winning, surfacing and the pilot's override, and no lurch when an event clears.
#include <gtest/gtest.h>

#include "tritonz/propulsion/propulsion_controller.hpp"
#include "tritonz/propulsion/safety_monitor.hpp"

namespace tritonz::propulsion {
namespace {

using namespace std::chrono_literals;

class SafetyTest : public ::testing::Test {
protected:
    SafetyTest() : frame_(load_frame_file(std::string(TRITONZ_DEPLOY_DIR) + "/config/frame.yaml")) {
        const auto root = ConfigSection::load_file(std::string(TRITONZ_DEPLOY_DIR) + "/config/propulsion.yaml");
        params_ = load_controller_params(root, frame_);
        params_.slew_per_s = 0;
        safety_params_ = load_safety_params(root.section("safety"));
    }
    static PilotInput input(double surge, double heave = 0) { return PilotInput{surge, 0, heave, 0, 1.0, Source::Topside, 1}; }

    // Runs monitor and controller together for `d` at 50 Hz, with the pilot holding `pilot`.
    Outputs run(SafetyMonitor& m, PropulsionController& c, TimePoint& t, Duration d, const PilotInput& pilot) {
        Outputs out;
        for (Duration e{0}; e < d; e += 20ms) {
            t += 20ms;
            c.on_pilot_input(pilot, t);
            c.set_safety(m.update(t), m.params().limit_gain, m.params().surface_heave, t);
            out = c.update(t);
        }
        return out;
    }
    // Vertical thrusters' mean effort: negative pushes up (heave is + down).
    double vertical(const Outputs& o) const {
        double sum = 0;
        int n = 0;
        for (std::size_t i = 0; i < frame_.thrusters.size(); ++i) {
            if (frame_.thrusters[i].name.rfind("v_", 0) == 0) {
                sum += o.efforts[i];
                ++n;
            }
        }
        return sum / n;
    }
    double horizontal(const Outputs& o) const { return o.efforts[0]; }

    PropulsionController armed(TimePoint t) {
        PropulsionController c(frame_, params_);
        c.on_pilot_input(input(0), t);
        EXPECT_FALSE(c.arm(t).has_value());
        return c;
    }

    Frame frame_;
    ControllerParams params_;
    SafetyParams safety_params_;
};

TEST_F(SafetyTest, ShippedConfigActions) {
    EXPECT_EQ(safety_params_.rules[0].action, SafetyAction::Surface);    // leak
    EXPECT_EQ(safety_params_.rules[1].action, SafetyAction::LimitGain);  // low battery
    EXPECT_EQ(safety_params_.rules[2].action, SafetyAction::Surface);    // critical battery
}

TEST_F(SafetyTest, LeakSurfacesAfterItsDebounceAndIsTheFailsafeReason) {
    SafetyMonitor m(safety_params_);
    TimePoint t{0};
    auto c = armed(t);
    run(m, c, t, 1s, input(0.5));
    m.on_leak(true, "hull", t);
    const TimePoint leak_at = t;
    Outputs o = run(m, c, t, 900ms, input(0.5));
    EXPECT_GT(horizontal(o), 0.1);  // within the 1 s debounce the pilot still drives
    EXPECT_FALSE(c.status().failsafe_active);
    o = run(m, c, t, 200ms, input(0.5));
    EXPECT_LT(vertical(o), -0.3);              // up-thrust
    EXPECT_NEAR(horizontal(o), 0.0, 1e-9);      // and nothing else
    EXPECT_TRUE(c.status().failsafe_active);
    EXPECT_EQ(c.status().failsafe_reason, FailsafeReason::Leak);
    ASSERT_TRUE(c.status().last_event);
    EXPECT_EQ(c.status().last_event->reason, FailsafeReason::Leak);
    EXPECT_EQ(c.status().last_event->detail, "leak detected (hull): surfacing");
    EXPECT_GE(c.status().last_event->when - leak_at, 1s);
    EXPECT_LE(c.status().last_event->when - leak_at, 1s + 20ms);
}

TEST_F(SafetyTest, ThePilotOverridesSurfacingByCentringThenFlying) {
    SafetyMonitor m(safety_params_);
    TimePoint t{0};
    auto c = armed(t);
    m.on_leak(true, "hull", t);
    Outputs o = run(m, c, t, 2s, input(0.5));
    ASSERT_LT(vertical(o), -0.3);
    o = run(m, c, t, 200ms, input(0.8));  // pushing without centring first does not override
    EXPECT_LT(vertical(o), -0.3);
    run(m, c, t, 100ms, input(0));
    o = run(m, c, t, 100ms, input(0.8));
    EXPECT_GT(horizontal(o), 0.1);
    EXPECT_NEAR(vertical(o), 0.0, 0.05);
}

TEST_F(SafetyTest, DisarmingEndsSurfacing) {
    SafetyMonitor m(safety_params_);
    TimePoint t{0};
    auto c = armed(t);
    m.on_leak(true, "hull", t);
    run(m, c, t, 2s, input(0));
    c.disarm();
    const Outputs o = run(m, c, t, 100ms, input(0));
    for (const auto p : o.pwm_us) EXPECT_EQ(p, params_.pwm.neutral_us);
}

TEST_F(SafetyTest, LowBatteryLimitsTheGain) {
    SafetyMonitor m(safety_params_);
    TimePoint t{0};
    auto c = armed(t);
    const double full = horizontal(run(m, c, t, 200ms, input(1.0)));
    m.on_battery(true, false, 20, t);
    run(m, c, t, 2100ms, input(1.0));
    const Outputs o = run(m, c, t, 100ms, input(1.0));
    EXPECT_NEAR(horizontal(o), full * 0.5, 1e-6);
    EXPECT_EQ(c.status().failsafe_reason, FailsafeReason::LowBattery);
    // The status says the gain applied, not the pilot's 1.0 (issue 23, item 8).
    EXPECT_DOUBLE_EQ(c.status().gain, 0.5);
    c.on_pilot_input(input(1.0), t);
    EXPECT_DOUBLE_EQ(c.status().gain, 0.5);
}

TEST_F(SafetyTest, CriticalBatteryOutranksLow) {
    SafetyMonitor m(safety_params_);
    TimePoint t{0};
    auto c = armed(t);
    m.on_battery(true, true, 8, t);
    const Outputs o = run(m, c, t, 2100ms, input(0.5));
    EXPECT_LT(vertical(o), -0.3);
    EXPECT_EQ(c.status().failsafe_reason, FailsafeReason::CriticalBattery);
    EXPECT_EQ(c.status().last_event->detail, "battery critical (8 %): surfacing");
}

TEST_F(SafetyTest, WhenAnEventClearsThePilotDrivesOnlyFromCentredSticks) {
    SafetyMonitor m(safety_params_);
    TimePoint t{0};
    auto c = armed(t);
    m.on_battery(true, false, 20, t);
    run(m, c, t, 3s, input(1.0));
    m.on_battery(false, false, 40, t);
    Outputs o = run(m, c, t, 2100ms, input(1.0));  // cleared after its debounce: stick still pushed
    EXPECT_NEAR(horizontal(o), 0.0, 1e-9);         // nothing lurches
    EXPECT_EQ(c.status().failsafe_reason, FailsafeReason::None);
    run(m, c, t, 100ms, input(0));
    o = run(m, c, t, 100ms, input(1.0));
    EXPECT_GT(horizontal(o), 0.5);  // full gain again
}

TEST_F(SafetyTest, DisarmActionDisarmsAndRefusesArmingWhileItLasts) {
    safety_params_.rules[3] = SafetyRule{SafetyAction::Disarm, 5s};  // over-temperature
    SafetyMonitor m(safety_params_);
    TimePoint t{0};
    auto c = armed(t);
    m.on_environment(60, true, t);
    run(m, c, t, 4900ms, input(0));
    EXPECT_TRUE(c.status().armed);
    run(m, c, t, 200ms, input(0));
    EXPECT_FALSE(c.status().armed);
    EXPECT_TRUE(c.status().last_event->disarmed);
    EXPECT_EQ(c.status().last_event->reason, FailsafeReason::OverTemperature);
    const auto refusal = c.arm(t);
    ASSERT_TRUE(refusal);
    EXPECT_EQ(*refusal, "hull at 60 C: disarmed");
    m.on_environment(50, true, t);  // under 55 - 3 hysteresis
    run(m, c, t, 5100ms, input(0));
    EXPECT_FALSE(c.arm(t).has_value());
}

TEST_F(SafetyTest, OverTemperatureHasHysteresisAndIgnoresInvalidReadings) {
    SafetyMonitor m(safety_params_);
    TimePoint t{0};
    m.on_environment(56, true, t);
    m.update(t);
    t += 6s;
    EXPECT_EQ(m.update(t).action, SafetyAction::LimitGain);
    m.on_environment(54, true, t);  // under the threshold, inside the hysteresis band
    t += 10s;
    EXPECT_EQ(m.update(t).action, SafetyAction::LimitGain);
    m.on_environment(0, false, t);  // an invalid reading clears nothing
    t += 10s;
    EXPECT_EQ(m.update(t).action, SafetyAction::LimitGain);
}

TEST_F(SafetyTest, SensingGoingSilentIsAnEventOnlyAfterItWasHeard) {
    SafetyMonitor m(safety_params_);
    TimePoint t{0};
    t += 60s;
    EXPECT_EQ(m.update(t).action, SafetyAction::None);  // no sensing on this vehicle at all
    m.on_leak(false, "hull", t);
    t += 4s;
    EXPECT_EQ(m.update(t).action, SafetyAction::None);
    t += 1100ms;
    const auto d = m.update(t);
    EXPECT_EQ(d.action, SafetyAction::Warn);
    EXPECT_EQ(d.condition, SafetyCondition::SensingSilent);
    m.on_battery(false, false, 80, t);
    EXPECT_EQ(m.update(t).action, SafetyAction::None);
}

TEST_F(SafetyTest, BadConfigNamesTheKey) {
    const auto c = ConfigSection::from_string("leak: {action: explode}\n", "propulsion.yaml");
    try {
        load_safety_params(c);
        FAIL() << "accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("leak.action"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace tritonz::propulsion
