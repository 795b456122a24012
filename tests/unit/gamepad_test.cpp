#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <unistd.h>

#include "gamepad_mapping.hpp"
#include "gamepad_pilot.hpp"

namespace tritonz::cli {
namespace {

using namespace std::chrono_literals;

constexpr std::size_t kLeftX = 0, kLeftY = 1, kRightX = 2, kRightY = 3;

std::size_t button(std::string_view name) {
    return static_cast<std::size_t>(std::find(kPadButtonNames.begin(), kPadButtonNames.end(), name) - kPadButtonNames.begin());
}

TEST(GamepadAxis, DeadBandThenExpo) {
    const AxisMapping linear{0, false, 0.1, 0.0};
    EXPECT_EQ(shape_axis(0.0, linear), 0.0);
    EXPECT_EQ(shape_axis(0.1, linear), 0.0);     // the dead band's edge is still centre
    EXPECT_EQ(shape_axis(-0.09, linear), 0.0);
    EXPECT_NEAR(shape_axis(0.1001, linear), 0.0001 / 0.9, 1e-12);  // starts from 0, no jump
    EXPECT_NEAR(shape_axis(0.55, linear), 0.5, 1e-12);              // (0.55 - 0.1) / 0.9
    EXPECT_NEAR(shape_axis(-0.55, linear), -0.5, 1e-12);
    EXPECT_DOUBLE_EQ(shape_axis(1.0, linear), 1.0);
    EXPECT_DOUBLE_EQ(shape_axis(-1.0, linear), -1.0);

    const AxisMapping cubic{0, false, 0.0, 1.0};
    EXPECT_NEAR(shape_axis(0.5, cubic), 0.125, 1e-12);
    EXPECT_DOUBLE_EQ(shape_axis(1.0, cubic), 1.0);
    const AxisMapping mixed{0, false, 0.0, 0.3};
    EXPECT_NEAR(shape_axis(0.5, mixed), 0.7 * 0.5 + 0.3 * 0.125, 1e-12);
    EXPECT_LT(shape_axis(0.5, mixed), 0.5);  // finer near centre than linear

    const AxisMapping inverted{0, true, 0.1, 0.0};
    EXPECT_NEAR(shape_axis(-0.55, inverted), 0.5, 1e-12);
    EXPECT_NEAR(shape_axis(0.55, inverted), -0.5, 1e-12);
}

TEST(GamepadMapping, DefaultsAreArduSubsLayout) {
    const auto m = GamepadMapping::defaults();
    EXPECT_EQ(kPadAxisNames[static_cast<std::size_t>(m.drive[0].axis)], "righty");
    EXPECT_TRUE(m.drive[0].invert);  // stick up (-1) is forward
    EXPECT_EQ(kPadAxisNames[static_cast<std::size_t>(m.drive[1].axis)], "rightx");
    EXPECT_EQ(kPadAxisNames[static_cast<std::size_t>(m.drive[2].axis)], "lefty");
    EXPECT_FALSE(m.drive[2].invert);  // stick up (-1) is up (heave - )
    EXPECT_EQ(kPadAxisNames[static_cast<std::size_t>(m.drive[3].axis)], "leftx");
    EXPECT_EQ(kPadButtonNames[static_cast<std::size_t>(m.button(PadFunction::Arm))], "start");
    EXPECT_EQ(kPadButtonNames[static_cast<std::size_t>(m.button(PadFunction::Disarm))], "back");
    EXPECT_EQ(kPadButtonNames[static_cast<std::size_t>(m.button(PadFunction::GainUp))], "rightshoulder");
    EXPECT_EQ(kPadButtonNames[static_cast<std::size_t>(m.button(PadFunction::GainDown))], "leftshoulder");
}

class GamepadMappingFile : public ::testing::Test {
protected:
    std::string write(const std::string& text) {
        std::ofstream(path_) << text;
        return path_;
    }
    void TearDown() override { std::filesystem::remove(path_); }
    std::string path_ = (std::filesystem::temp_directory_path() / ("gamepad-" + std::to_string(::getpid()) + ".yaml")).string();
};

TEST_F(GamepadMappingFile, WhatShowMappingPrintsReadsBackTheSame) {
    auto m = GamepadMapping::defaults();
    m.drive[3].expo = 0.5;
    m.drive[1].invert = true;
    m.buttons[static_cast<std::size_t>(PadFunction::Centre)] = -1;
    m.gain_step = 0.2;
    const auto back = GamepadMapping::load(write(m.yaml()));
    EXPECT_EQ(back.origin, path_);
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(back.drive[i].axis, m.drive[i].axis);
        EXPECT_EQ(back.drive[i].invert, m.drive[i].invert);
        EXPECT_DOUBLE_EQ(back.drive[i].deadband, m.drive[i].deadband);
        EXPECT_DOUBLE_EQ(back.drive[i].expo, m.drive[i].expo);
    }
    EXPECT_EQ(back.buttons, m.buttons);
    EXPECT_DOUBLE_EQ(back.gain_step, 0.2);
}

TEST_F(GamepadMappingFile, APartialFileKeepsTheRestDefault) {
    const auto m = GamepadMapping::load(write("axes:\n  surge: {axis: lefty, invert: true}\n  heave: {axis: righty}\nbuttons:\n  centre: none\n"));
    EXPECT_EQ(kPadAxisNames[static_cast<std::size_t>(m.drive[0].axis)], "lefty");
    EXPECT_EQ(kPadAxisNames[static_cast<std::size_t>(m.drive[2].axis)], "righty");
    EXPECT_DOUBLE_EQ(m.drive[0].deadband, 0.08);
    EXPECT_EQ(m.button(PadFunction::Centre), -1);
    EXPECT_EQ(m.button(PadFunction::Arm), static_cast<int>(button("start")));
}

TEST_F(GamepadMappingFile, MistakesNameTheFileLineAndKey) {
    const auto error = [&](const std::string& text) {
        try {
            GamepadMapping::load(write(text));
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(error("axes:\n  surge: {axis: stick}\n").find("axes.surge.axis"), std::string::npos);
    EXPECT_NE(error("axes:\n  surge: {deadband: 0.9}\n").find("axes.surge.deadband"), std::string::npos);
    EXPECT_NE(error("axes:\n  sway: {axis: righty}\n").find("righty already drives surge"), std::string::npos);
    EXPECT_NE(error("buttons:\n  disarm: start\n").find("start is already arm"), std::string::npos);
    const auto typo = error("buttons:\n  arn: a\n");
    EXPECT_NE(typo.find("buttons.arn"), std::string::npos) << typo;
    EXPECT_NE(typo.find(path_ + ":2"), std::string::npos) << typo;
}

TEST(GamepadMapping, TheWebPageGetsItAsJson) {
    const auto j = GamepadMapping::defaults().json();
    EXPECT_NE(j.find(R"("surge":{"axis":"righty","invert":true,"deadband":0.08,"expo":0.3})"), std::string::npos) << j;
    EXPECT_NE(j.find(R"("arm":"start")"), std::string::npos) << j;
    EXPECT_NE(j.find(R"("gain_step":0.1)"), std::string::npos) << j;
}

GamepadMapping linear_mapping() {
    auto m = GamepadMapping::defaults();
    for (auto& a : m.drive) {
        a.deadband = 0.1;
        a.expo = 0.0;
    }
    return m;
}

PadReport centred() { return {}; }
PadReport stick(std::size_t axis, double v) {
    PadReport r;
    r.axes[axis] = v;
    return r;
}
PadReport with(PadReport r, std::string_view b) {
    r.buttons[button(b)] = true;
    return r;
}

// The pad heard centred long enough to drive, by TimePoint{0}.
void settled(GamepadPilot& p) {
    p.report(centred(), TimePoint{-200ms});
    p.report(centred(), TimePoint{-50ms});
}

TEST(GamepadPilot, NothingIsSentUntilAPadIsHeard) {
    GamepadPilot p(linear_mapping());
    EXPECT_EQ(p.phase(TimePoint{0ms}), PadPhase::Absent);
    EXPECT_FALSE(p.command(TimePoint{0ms}));
    EXPECT_EQ(p.arm_refusal(TimePoint{0ms}), "arm refused: no valid gamepad is heard");
}

TEST(GamepadPilot, ProportionalFromCentredSticks) {
    GamepadPilot p(linear_mapping());
    settled(p);
    EXPECT_EQ(p.phase(TimePoint{0ms}), PadPhase::Driving);
    p.report(stick(kRightY, -0.55), TimePoint{50ms});  // half forward
    const auto c = p.command(TimePoint{50ms});
    ASSERT_TRUE(c);
    EXPECT_NEAR(c->surge, 0.5, 1e-12);
    EXPECT_EQ(c->sway, 0.0);
    EXPECT_DOUBLE_EQ(c->gain, 0.5);
    auto r = stick(kLeftY, 1.0);  // full down
    r.axes[kLeftX] = -0.55;       // half left
    r.axes[kRightX] = 0.05;       // inside the dead band
    p.report(r, TimePoint{100ms});
    const auto d = p.command(TimePoint{100ms});
    EXPECT_DOUBLE_EQ(d->heave, 1.0);
    EXPECT_NEAR(d->yaw, -0.5, 1e-12);
    EXPECT_EQ(d->sway, 0.0);
    EXPECT_EQ(d->surge, 0.0);
    EXPECT_EQ(p.text(TimePoint{100ms}), "pad surge +0.00 sway +0.00 heave +1.00 yaw -0.50");
}

TEST(GamepadPilot, APadThatAppearsWithAStickHeldSendsNeutralUntilCentred) {
    GamepadPilot p(linear_mapping());
    p.report(stick(kRightY, -0.8), TimePoint{0ms});
    EXPECT_EQ(p.phase(TimePoint{0ms}), PadPhase::WaitingForCentre);
    auto c = p.command(TimePoint{0ms});
    ASSERT_TRUE(c);  // neutral goes out: the link is live, nothing moves
    EXPECT_EQ(c->surge, 0.0);
    EXPECT_EQ(p.arm_refusal(TimePoint{0ms}), "arm refused: the pad's surge stick is off centre (-0.80); centre it first");
    p.report(stick(kRightY, -0.3), TimePoint{50ms});  // moved, still not centred
    EXPECT_EQ(p.command(TimePoint{50ms})->surge, 0.0);
    p.report(stick(kRightY, -0.05), TimePoint{200ms});  // inside the dead band
    EXPECT_EQ(p.phase(TimePoint{200ms}), PadPhase::Driving);
    EXPECT_FALSE(p.arm_refusal(TimePoint{200ms}));
    p.report(stick(kRightY, -0.55), TimePoint{250ms});
    EXPECT_NEAR(p.command(TimePoint{250ms})->surge, 0.5, 1e-12);
}

TEST(GamepadPilot, ZerosAsThePadOpensAreNotCentredSticks) {
    // A HIDAPI pad reads zeros until its first input report: centre counts from kSettleAfter on.
    GamepadPilot p(linear_mapping());
    p.report(centred(), TimePoint{0ms});
    EXPECT_EQ(p.phase(TimePoint{0ms}), PadPhase::WaitingForCentre);
    p.report(stick(kRightY, -1.0), TimePoint{50ms});  // the real state: held forward
    EXPECT_EQ(p.command(TimePoint{50ms})->surge, 0.0);
    p.report(stick(kRightY, -1.0), TimePoint{300ms});
    EXPECT_EQ(p.command(TimePoint{300ms})->surge, 0.0);
    p.report(centred(), TimePoint{350ms});
    EXPECT_EQ(p.phase(TimePoint{350ms}), PadPhase::Driving);
}

TEST(GamepadPilot, UnpluggedOrSilentStopsAtOnceAndComesBackOnlyCentred) {
    GamepadPilot p(linear_mapping());
    settled(p);
    p.report(stick(kRightY, -1.0), TimePoint{50ms});
    p.lost("unplugged");
    EXPECT_FALSE(p.command(TimePoint{50ms}));
    EXPECT_EQ(p.take_log(), "gamepad lost (unplugged): commands stopped, propulsion goes neutral at its pilot timeout");
    EXPECT_FALSE(p.take_log());
    // Plugged in again with the stick still forward: neutral, not forward.
    p.report(stick(kRightY, -1.0), TimePoint{1000ms});
    EXPECT_EQ(p.command(TimePoint{1000ms})->surge, 0.0);
    p.report(centred(), TimePoint{1050ms});
    EXPECT_EQ(p.command(TimePoint{1050ms})->surge, 0.0);
    p.report(centred(), TimePoint{1200ms});
    p.report(stick(kRightY, -1.0), TimePoint{1250ms});
    EXPECT_EQ(p.command(TimePoint{1250ms})->surge, 1.0);
    // Silent: still "there" for 250 ms, then nothing is sent.
    EXPECT_TRUE(p.command(TimePoint{1250ms} + GamepadPilot::kSilentAfter));
    EXPECT_FALSE(p.command(TimePoint{1250ms} + GamepadPilot::kSilentAfter + 1ms));
    EXPECT_EQ(p.text(TimePoint{1600ms}), "pad: NONE, commands stopped");
    // Heard again, stick held: a fresh start, logged.
    p.report(stick(kRightY, -1.0), TimePoint{2000ms});
    EXPECT_EQ(p.command(TimePoint{2000ms})->surge, 0.0);
    const auto log = p.take_log();
    ASSERT_TRUE(log);
    EXPECT_NE(log->find("gamepad: silent for 0.75 s"), std::string::npos) << *log;
}

TEST(GamepadPilot, NaNOrOutOfRangeIsIgnoredWithOneLogLine) {
    GamepadPilot p(linear_mapping());
    settled(p);
    p.report(stick(kRightY, -1.0), TimePoint{50ms});
    p.report(stick(kRightY, std::numeric_limits<double>::quiet_NaN()), TimePoint{100ms});
    EXPECT_FALSE(p.command(TimePoint{100ms}));
    EXPECT_EQ(p.phase(TimePoint{100ms}), PadPhase::Ignored);
    const auto log = p.take_log();
    ASSERT_TRUE(log);
    EXPECT_NE(log->find("axis righty reports nan"), std::string::npos) << *log;
    p.report(stick(kLeftX, 1.7), TimePoint{150ms});
    p.report(stick(kFirstTrigger, -0.5), TimePoint{200ms});  // a trigger below rest
    EXPECT_FALSE(p.take_log());  // one line for the episode
    EXPECT_FALSE(p.command(TimePoint{200ms}));
    // Valid again, still pushed: neutral; centred: drives.
    p.report(stick(kRightY, -1.0), TimePoint{250ms});
    EXPECT_EQ(p.command(TimePoint{250ms})->surge, 0.0);
    p.report(centred(), TimePoint{300ms});
    p.report(centred(), TimePoint{400ms});
    p.report(stick(kRightY, -1.0), TimePoint{450ms});
    EXPECT_EQ(p.command(TimePoint{450ms})->surge, 1.0);
    // A pad's rounding a hair past full scale is a stick position, not garbage.
    p.report(stick(kRightY, -1.0005), TimePoint{500ms});
    EXPECT_EQ(p.command(TimePoint{500ms})->surge, 1.0);
}

TEST(GamepadPilot, ButtonsActOnPressNotWhileHeld) {
    GamepadPilot p(linear_mapping());
    // Start held as the pad appears: not a press.
    EXPECT_TRUE(p.report(with(centred(), "start"), TimePoint{0ms}).empty());
    EXPECT_TRUE(p.report(centred(), TimePoint{50ms}).empty());
    EXPECT_EQ(p.report(with(centred(), "start"), TimePoint{100ms}), std::vector{TeleopAction::Arm});
    EXPECT_TRUE(p.report(with(centred(), "start"), TimePoint{150ms}).empty());  // still held
    EXPECT_EQ(p.report(with(centred(), "back"), TimePoint{200ms}), std::vector{TeleopAction::Disarm});
    EXPECT_EQ(p.report(with(centred(), "dpup"), TimePoint{250ms}), std::vector{TeleopAction::ModeDepthHold});
    EXPECT_EQ(p.report(with(centred(), "dpleft"), TimePoint{300ms}), std::vector{TeleopAction::ModeHeadingHold});
    EXPECT_EQ(p.report(with(centred(), "dpright"), TimePoint{350ms}), std::vector{TeleopAction::ModeStabilize});
    EXPECT_EQ(p.report(with(centred(), "dpdown"), TimePoint{400ms}), std::vector{TeleopAction::ModeManual});
}

TEST(GamepadPilot, ShouldersStepTheGainWithinLimits) {
    GamepadPilot p(linear_mapping());
    TimePoint t{0ms};
    p.report(centred(), t);
    const auto press = [&](std::string_view b) {
        p.report(with(centred(), b), t += 50ms);
        p.report(centred(), t += 50ms);
    };
    press("rightshoulder");
    EXPECT_DOUBLE_EQ(p.gain(), 0.6);
    p.report(with(centred(), "rightshoulder"), t += 50ms);
    p.report(with(centred(), "rightshoulder"), t += 50ms);  // held: one step
    EXPECT_DOUBLE_EQ(p.gain(), 0.7);
    p.report(centred(), t += 50ms);
    for (int i = 0; i < 10; ++i) {
        press("rightshoulder");
    }
    EXPECT_DOUBLE_EQ(p.gain(), 1.0);
    for (int i = 0; i < 20; ++i) {
        press("leftshoulder");
    }
    EXPECT_DOUBLE_EQ(p.gain(), 0.1);  // never zero: a pad that asks for no thrust looks broken
    EXPECT_DOUBLE_EQ(p.command(t)->gain, 0.1);
}

TEST(GamepadPilot, CentreButtonHoldsNeutralUntilTheSticksReturn) {
    GamepadPilot p(linear_mapping());
    settled(p);
    p.report(with(stick(kRightY, -1.0), "x"), TimePoint{50ms});
    EXPECT_EQ(p.command(TimePoint{50ms})->surge, 0.0);
    EXPECT_EQ(p.take_log(), "gamepad: centre button: neutral until the sticks are centred");
    p.report(stick(kRightY, -1.0), TimePoint{100ms});
    EXPECT_EQ(p.command(TimePoint{100ms})->surge, 0.0);
    p.report(centred(), TimePoint{150ms});
    p.report(stick(kRightY, -1.0), TimePoint{200ms});
    EXPECT_EQ(p.command(TimePoint{200ms})->surge, 1.0);
}

TEST(GamepadPilot, GripperFollowsItsButtonsWhileDriving) {
    GamepadPilot p(linear_mapping());
    settled(p);
    p.report(with(centred(), "b"), TimePoint{50ms});
    EXPECT_EQ(p.gripper(TimePoint{50ms}), GripperKey::Open);
    p.report(with(centred(), "a"), TimePoint{100ms});
    EXPECT_EQ(p.gripper(TimePoint{100ms}), GripperKey::Close);
    p.report(with(with(centred(), "a"), "b"), TimePoint{150ms});
    EXPECT_EQ(p.gripper(TimePoint{150ms}), GripperKey::Released);  // both: nothing
    p.report(with(centred(), "a"), TimePoint{200ms});
    p.lost("unplugged");
    EXPECT_EQ(p.gripper(TimePoint{200ms}), GripperKey::Released);
    // Plugged in with "close" held: nothing until it is released and pressed again.
    p.report(with(centred(), "a"), TimePoint{1000ms});
    p.report(with(centred(), "a"), TimePoint{1200ms});
    EXPECT_EQ(p.phase(TimePoint{1200ms}), PadPhase::Driving);
    EXPECT_EQ(p.gripper(TimePoint{1200ms}), GripperKey::Released);
    p.report(centred(), TimePoint{1250ms});
    p.report(with(centred(), "a"), TimePoint{1300ms});
    EXPECT_EQ(p.gripper(TimePoint{1300ms}), GripperKey::Close);
}

}  // namespace
}  // namespace tritonz::cli

namespace tritonz::cli {
namespace {

TEST(GamepadMapping, TheShippedFileIsTheBuiltInLayout) {
    const auto shipped = GamepadMapping::load(TRITONZ_DEPLOY_DIR "/config/gamepad.yaml");
    const auto builtin = GamepadMapping::defaults();
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(shipped.drive[i].axis, builtin.drive[i].axis) << kDriveAxisNames[i];
        EXPECT_EQ(shipped.drive[i].invert, builtin.drive[i].invert) << kDriveAxisNames[i];
        EXPECT_DOUBLE_EQ(shipped.drive[i].deadband, builtin.drive[i].deadband) << kDriveAxisNames[i];
        EXPECT_DOUBLE_EQ(shipped.drive[i].expo, builtin.drive[i].expo) << kDriveAxisNames[i];
    }
    EXPECT_EQ(shipped.buttons, builtin.buttons);
    EXPECT_DOUBLE_EQ(shipped.gain_step, builtin.gain_step);
    EXPECT_DOUBLE_EQ(shipped.initial_gain, builtin.initial_gain);
}

}  // namespace
}  // namespace tritonz::cli
