#include <gtest/gtest.h>

#include "teleop_keys.hpp"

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
    EXPECT_EQ(k.press('W', TimePoint{}), TeleopAction::None);
    EXPECT_EQ(k.command(TimePoint{}).surge, 1.0);  // caps lock does not stop the pilot
}

}  // namespace
}  // namespace tritonz::cli
