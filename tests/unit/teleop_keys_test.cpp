#include <gtest/gtest.h>

#include "teleop_keys.hpp"
#include "compass.hpp"
#include "teleop_screen.hpp"

namespace tritonz::cli {
namespace {

using namespace std::chrono_literals;

TEST(TeleopKeys, HeldWhileRepeatsComeNeutralWhenTheyStop) {
    TeleopKeys k;
    k.press('w', TimePoint{0ms});
    EXPECT_DOUBLE_EQ(k.command(TimePoint{400ms}).surge, 1.0);  // waiting for auto-repeat to start
    EXPECT_DOUBLE_EQ(k.command(TimePoint{0ms} + TeleopKeys::kFirstHold + 1ms).surge, 0.0);  // a single tap ends
    k.press('w', TimePoint{1000ms});
    k.press('w', TimePoint{1500ms});  // auto-repeat started
    k.press('w', TimePoint{1530ms});
    EXPECT_DOUBLE_EQ(k.command(TimePoint{1600ms}).surge, 1.0);
    EXPECT_DOUBLE_EQ(k.command(TimePoint{1530ms} + TeleopKeys::kRepeatHold + 1ms).surge, 0.0);  // released
}

TEST(TeleopKeys, AxesAndGain) {
    TeleopKeys k;
    const TimePoint t{0ms};
    k.press('s', t);
    k.press('d', t);
    k.press('r', t);
    k.press('q', t);
    auto c = k.command(t);
    EXPECT_EQ(c.surge, -1.0);
    EXPECT_EQ(c.yaw, 1.0);
    EXPECT_EQ(c.heave, -1.0);  // r is up
    EXPECT_EQ(c.sway, -1.0);
    EXPECT_DOUBLE_EQ(c.gain, 0.5);
    k.press('+', t);
    k.press('+', t);
    EXPECT_NEAR(k.gain(), 0.7, 1e-9);
    for (int i = 0; i < 20; ++i) {
        k.press('-', t);
    }
    EXPECT_NEAR(k.gain(), 0.1, 1e-9);  // never zero: a zero gain would look like a dead stick
}

TEST(TeleopKeys, GripperKeysArePressAndHold) {
    TeleopKeys k;
    EXPECT_EQ(k.gripper(TimePoint{0ms}), GripperKey::Released);
    k.press('c', TimePoint{0ms});
    k.press('c', TimePoint{500ms});
    k.press('c', TimePoint{530ms});
    EXPECT_EQ(k.gripper(TimePoint{560ms}), GripperKey::Close);
    EXPECT_EQ(k.command(TimePoint{560ms}).surge, 0.0);  // the gripper keys move nothing else
    EXPECT_EQ(k.gripper(TimePoint{530ms} + TeleopKeys::kRepeatHold + 1ms), GripperKey::Released);
    k.press('o', TimePoint{2000ms});
    EXPECT_EQ(k.gripper(TimePoint{2100ms}), GripperKey::Open);
    k.press('c', TimePoint{2050ms});
    EXPECT_EQ(k.gripper(TimePoint{2100ms}), GripperKey::Released);  // both: neither
}

TEST(TeleopKeys, ActionKeys) {
    TeleopKeys k;
    EXPECT_EQ(k.press('x', TimePoint{}), TeleopAction::Arm);
    EXPECT_EQ(k.press(' ', TimePoint{}), TeleopAction::Disarm);
    EXPECT_EQ(k.press(27, TimePoint{}), TeleopAction::Quit);
    EXPECT_EQ(k.press('1', TimePoint{}), TeleopAction::ModeManual);
    EXPECT_EQ(k.press('2', TimePoint{}), TeleopAction::ModeDepthHold);
    EXPECT_EQ(k.press('3', TimePoint{}), TeleopAction::ModeHeadingHold);
    EXPECT_EQ(k.press('4', TimePoint{}), TeleopAction::ModeStabilize);
    EXPECT_EQ(k.press('W', TimePoint{}), TeleopAction::None);
    EXPECT_EQ(k.command(TimePoint{}).surge, 1.0);  // caps lock does not stop the pilot
}

}  // namespace
}  // namespace tritonz::cli

namespace tritonz::cli {
namespace {

using namespace std::chrono_literals;

const PropulsionSeen kArmedTopside{true, false, "NONE", "TOPSIDE", 1.0};

TEST(TeleopScreen, AStatusOlderThanTheStalenessLimitIsNeverShownAsLive) {
    TeleopScreen s;
    EXPECT_EQ(s.propulsion_text(kArmedTopside, 1400ms, 1.0), "ARMED    in control: TOPSIDE  ");
    const std::string lost = s.propulsion_text(kArmedTopside, TeleopScreen::kStaleAfter, 1.0);
    EXPECT_EQ(lost, "PROPULSION LOST: no status for 1.5 s");
    EXPECT_EQ(s.propulsion_text(kArmedTopside, 12s, 1.0), "PROPULSION LOST: no status for 12.0 s");
    EXPECT_EQ(s.propulsion_text(std::nullopt, std::nullopt, 1.0), "NO PROPULSION: no status heard");
}

TEST(TeleopScreen, FailsafeReasonAndTheGainAppliedWhenACapLimitsIt) {
    TeleopScreen s;
    const Duration t{0s};
    PropulsionSeen limited = kArmedTopside;
    limited.failsafe = true;
    limited.failsafe_reason = "LOW_BATTERY";
    limited.gain = 0.5;
    EXPECT_EQ(s.propulsion_text(limited, t, 1.0), "ARMED    in control: TOPSIDE   FAILSAFE LOW_BATTERY gain applied 0.50");
    EXPECT_EQ(s.propulsion_text(limited, t, 0.5), "ARMED    in control: TOPSIDE   FAILSAFE LOW_BATTERY");
}

TEST(TeleopScreen, OutrankedFirstAndWhoElseArmedOrDisarmed) {
    TeleopScreen s;
    PropulsionSeen seen = kArmedTopside;
    seen.outranked_by = "TOPSIDE 'tritonz-topic-pub' (strength 100) is in control";
    seen.armed_state_by = "tritonz-web";
    EXPECT_EQ(s.propulsion_text(seen, 0s, 1.0),
              "OUTRANKED: TOPSIDE 'tritonz-topic-pub' (strength 100) is in control (ARMED) (armed by tritonz-web)");
    seen.outranked_by.clear();
    seen.armed = false;
    seen.armed_state_by = "tritonz-teleop";  // this pilot's own: its answer says so already
    EXPECT_EQ(s.propulsion_text(seen, 0s, 1.0), "disarmed in control: TOPSIDE  ");
}

TEST(TeleopScreen, WhyItStoppedIsShownWhileDisarmed) {
    TeleopScreen s;
    PropulsionSeen seen = kArmedTopside;
    seen.last_event = "PROPULSION_RESTART: previous process (pid 812) lost at 09:12:03 while armed";
    EXPECT_EQ(s.propulsion_text(seen, 0s, 1.0), "ARMED    in control: TOPSIDE  ");  // armed: an event of this flight, not a stop
    seen.armed = false;
    EXPECT_EQ(s.propulsion_text(seen, 0s, 1.0),
              "disarmed in control: TOPSIDE   | stopped: PROPULSION_RESTART: previous process (pid 812) lost at 09:12:03 while armed");
}

TEST(TeleopScreen, DepthAndHeadingAreNeverShownStaleAsLive) {
    EXPECT_EQ(TeleopScreen::navigation_text({1.234, 100ms, 45, 20ms}), "depth 1.23 m hdg 045");
    EXPECT_EQ(TeleopScreen::navigation_text({1.234, TeleopScreen::kNavigationStaleAfter, 45, 20ms}),
              "depth STALE (1.0 s old) hdg 045");
    EXPECT_EQ(TeleopScreen::navigation_text({1.234, 100ms, 45, 2500ms}), "depth 1.23 m hdg STALE (2.5 s old)");
    EXPECT_EQ(TeleopScreen::navigation_text({}), "no depth no hdg");
    NavigationSeen failed{1.234, 100ms, 45, 20ms};
    failed.depth_valid = false;
    EXPECT_EQ(TeleopScreen::navigation_text(failed), "depth INVALID hdg 045");
}

TEST(TeleopScreen, TheHoldAndItsTargetsFollowTheArmState) {
    TeleopScreen s;
    PropulsionSeen seen = kArmedTopside;
    seen.hold = "STABILIZE 1.50 m 090";
    EXPECT_EQ(s.propulsion_text(seen, 0s, 1.0), "ARMED    in control: TOPSIDE   STABILIZE 1.50 m 090");
}

TEST(CompassHeading, WholeDegreesFromZeroTo359) {
    EXPECT_EQ(compass_deg(0.0), 0);
    EXPECT_EQ(compass_deg(M_PI / 4), 45);
    EXPECT_EQ(compass_deg(-M_PI / 2), 270);
    EXPECT_EQ(compass_deg(M_PI), 180);
    EXPECT_EQ(compass_deg(-0.4 * M_PI / 180), 0);  // -0.4 deg rounds to 0, not -0 or 360
    EXPECT_EQ(compass_deg(-0.6 * M_PI / 180), 359);
}

TEST(TeleopScreen, AnAnswerFadesInsteadOfStandingBesideALaterState) {
    TeleopScreen s;
    EXPECT_EQ(s.answer_text(TimePoint{0s}), "");
    s.answer("armed", TimePoint{5s});
    EXPECT_EQ(s.answer_text(TimePoint{5s} + TeleopScreen::kAnswerShownFor - 1ms), "armed");
    EXPECT_EQ(s.answer_text(TimePoint{5s} + TeleopScreen::kAnswerShownFor), "");
}

}  // namespace
}  // namespace tritonz::cli
