// Arming and failsafe against a fake clock (ArduSub/PX4 behaviour, DESIGN.md section 4).
#include <gmock/gmock.h>
#include <cmath>
#include <gtest/gtest.h>

#include "tritonz/propulsion/propulsion_controller.hpp"

namespace tritonz::propulsion {
namespace {

using namespace std::chrono_literals;

class ControllerTest : public ::testing::Test {
protected:
    ControllerTest() : frame_(load_frame_file(std::string(TRITONZ_DEPLOY_DIR) + "/config/frame.yaml")) {
        const auto root = ConfigSection::load_file(std::string(TRITONZ_DEPLOY_DIR) + "/config/propulsion.yaml");
        params_ = load_controller_params(root, frame_);
        params_.slew_per_s = 0;  // tests of slew set it themselves
    }
    PropulsionController make() { return PropulsionController(frame_, params_); }
    static PilotInput centred() { return PilotInput{0, 0, 0, 0, 1.0, Source::Topside, 1}; }
    static PilotInput forward(std::uint32_t seq = 2) { return PilotInput{1, 0, 0, 0, 1.0, Source::Topside, seq}; }
    bool all_neutral(const Outputs& o) const {
        for (auto p : o.pwm_us) {
            if (p != params_.pwm.neutral_us) {
                return false;
            }
        }
        return true;
    }
    // Arms with a centred stick at `t`.
    PropulsionController armed_at(TimePoint t) {
        auto c = make();
        c.on_pilot_input(centred(), t);
        EXPECT_FALSE(c.arm(t).has_value());
        return c;
    }

    // The 50 Hz loop running from `from` (its last update) to `to`; what the last cycle gave.
    Outputs loop_until(PropulsionController& c, TimePoint from, TimePoint to) const {
        for (TimePoint t = from + period_; t < to; t += period_) {
            c.update(t);
        }
        return c.update(to);
    }

    Frame frame_;
    ControllerParams params_;
    const Duration tick_ = 1ms;
    const Duration period_ = 20ms;  // the 50 Hz control loop
};

TEST_F(ControllerTest, DisarmedIsNeutralWhateverTheInput) {
    auto c = make();
    c.on_pilot_input(forward(), TimePoint{0});
    const auto o = c.update(TimePoint{0});
    EXPECT_FALSE(o.armed);
    EXPECT_TRUE(all_neutral(o));
    EXPECT_EQ(o.command_seq, 2u);
}

TEST_F(ControllerTest, ArmingRefusals) {
    auto c = make();
    EXPECT_THAT(c.arm(TimePoint{0}).value_or(""), ::testing::HasSubstr("no live pilot input"));
    c.on_pilot_input(forward(), TimePoint{0});
    EXPECT_EQ(c.arm(TimePoint{0}).value_or(""), "pilot input is not centred");
    EXPECT_EQ(c.status().last_refusal, "pilot input is not centred");
    EXPECT_FALSE(c.status().armed);
    // Gain scales what counts as centred: a full stick at zero gain is centred.
    PilotInput zero_gain = forward();
    zero_gain.gain = 0.0;
    c.on_pilot_input(zero_gain, TimePoint{0});
    EXPECT_FALSE(c.arm(TimePoint{0}).has_value());
    EXPECT_TRUE(c.status().last_refusal.empty());
}

TEST_F(ControllerTest, ArmedForwardDrivesBothHorizontals) {
    auto c = armed_at(TimePoint{0});
    c.on_pilot_input(forward(), TimePoint{10ms});
    const auto o = c.update(TimePoint{10ms});
    EXPECT_TRUE(o.armed);
    EXPECT_EQ(o.pwm_us[static_cast<std::size_t>(frame_.index_of("h_port"))], 1900);
    EXPECT_EQ(o.pwm_us[static_cast<std::size_t>(frame_.index_of("h_stbd"))], 1100);  // wired reversed in the config
    EXPECT_DOUBLE_EQ(o.efforts[static_cast<std::size_t>(frame_.index_of("h_stbd"))], 1.0);
    EXPECT_EQ(o.command_seq, 2u);
}

TEST_F(ControllerTest, PilotLossNeutralAtTimeoutNotBefore) {
    auto c = armed_at(TimePoint{0});
    const TimePoint last_cmd{100ms};
    c.on_pilot_input(forward(), last_cmd);
    const TimePoint timeout = last_cmd + params_.pilot_timeout;

    auto o = loop_until(c, TimePoint{0}, timeout - tick_);
    EXPECT_FALSE(all_neutral(o)) << "neutral before the timeout";
    EXPECT_FALSE(c.status().failsafe_active);

    o = loop_until(c, timeout - tick_, timeout + period_);
    EXPECT_TRUE(all_neutral(o));
    EXPECT_TRUE(o.armed);
    EXPECT_TRUE(c.status().failsafe_active);
    EXPECT_EQ(c.status().failsafe_reason, FailsafeReason::PilotLoss);
    EXPECT_EQ(c.status().active_source, Source::None);
}

TEST_F(ControllerTest, DisarmsAfterTheLongerTimeoutAndStaysDisarmed) {
    auto c = armed_at(TimePoint{0});
    c.on_pilot_input(forward(), TimePoint{0});
    const TimePoint disarm_at = TimePoint{0} + params_.disarm_timeout;
    EXPECT_TRUE(loop_until(c, TimePoint{0}, disarm_at - tick_).armed);
    EXPECT_FALSE(loop_until(c, disarm_at - tick_, disarm_at + period_).armed);

    // The link returns, stick forward: still disarmed and neutral.
    c.on_pilot_input(forward(3), disarm_at + 1s);
    const auto o = c.update(disarm_at + 1s);
    EXPECT_FALSE(o.armed);
    EXPECT_TRUE(all_neutral(o));
    EXPECT_FALSE(c.status().failsafe_active);
    // Re-arming is the pilot's decision, with the stick centred.
    EXPECT_EQ(c.arm(disarm_at + 1s).value_or(""), "pilot input is not centred");
}

TEST_F(ControllerTest, PilotLossDisarmStaysVisibleAsTheLastEventUntilTheNextArm) {
    auto c = armed_at(TimePoint{0});
    c.on_pilot_input(forward(), TimePoint{0});
    EXPECT_FALSE(c.status().last_event.has_value());
    loop_until(c, TimePoint{0}, TimePoint{0} + params_.pilot_timeout + period_);
    ASSERT_TRUE(c.status().last_event.has_value());
    EXPECT_EQ(c.status().last_event->reason, FailsafeReason::PilotLoss);
    EXPECT_FALSE(c.status().last_event->disarmed);
    EXPECT_EQ(c.status().last_event->when, TimePoint{0} + params_.pilot_timeout);  // when it tripped, not when seen

    const TimePoint disarm_at = TimePoint{0} + params_.disarm_timeout;
    loop_until(c, TimePoint{0} + params_.pilot_timeout + period_, disarm_at + period_);
    ASSERT_TRUE(c.status().last_event.has_value());
    EXPECT_TRUE(c.status().last_event->disarmed);
    EXPECT_EQ(c.status().last_event->when, disarm_at);
    EXPECT_EQ(c.status().last_event->detail, "pilot input lost for 3.0 s: disarmed");
    // Long after, with the failsafe itself over, the pilot still sees why the vehicle stopped.
    c.on_pilot_input(centred(), disarm_at + 10s);
    c.update(disarm_at + 10s);
    EXPECT_FALSE(c.status().failsafe_active);
    ASSERT_TRUE(c.status().last_event.has_value());
    EXPECT_TRUE(c.status().last_event->disarmed);
    // Arming again is the acknowledgement.
    EXPECT_FALSE(c.arm(disarm_at + 10s).has_value());
    EXPECT_FALSE(c.status().last_event.has_value());
}

TEST_F(ControllerTest, OutputFaultDisarmsAndEveryLaterArmSaysWhy) {
    auto c = armed_at(TimePoint{0});
    c.on_output_fault("I2C /dev/i2c-1: write to register 6 failed: Remote I/O error", TimePoint{1s});
    const auto o = c.update(TimePoint{1s});
    EXPECT_FALSE(o.armed);
    EXPECT_TRUE(all_neutral(o));
    EXPECT_EQ(c.status().failsafe_reason, FailsafeReason::OutputFault);
    ASSERT_TRUE(c.status().last_event.has_value());
    EXPECT_TRUE(c.status().last_event->disarmed);
    c.on_pilot_input(centred(), TimePoint{2s});
    EXPECT_EQ(c.arm(TimePoint{2s}).value_or(""),
              "thruster output failed: I2C /dev/i2c-1: write to register 6 failed: Remote I/O error");
    EXPECT_EQ(c.status().last_refusal, c.arm(TimePoint{2s}).value_or(""));
}

TEST_F(ControllerTest, HoldModesNeedAFreshValidReadingOfTheirSensor) {
    auto c = make();
    EXPECT_EQ(c.request_mode(Mode::DepthHold, TimePoint{0}).value_or(""),
              "depth hold needs a fresh, valid depth: no sensing/depth yet");
    EXPECT_EQ(c.status().mode, Mode::Manual);
    EXPECT_EQ(c.status().last_refusal, "depth hold needs a fresh, valid depth: no sensing/depth yet");
    c.on_depth({1.0, false}, TimePoint{0});
    EXPECT_EQ(c.request_mode(Mode::DepthHold, TimePoint{0}).value_or(""), "depth hold needs a fresh, valid depth: sensing/depth invalid");
    c.on_depth({1.0, true}, TimePoint{0});
    EXPECT_EQ(c.request_mode(Mode::DepthHold, TimePoint{600ms}).value_or(""),
              "depth hold needs a fresh, valid depth: sensing/depth 0.6 s old");
    c.on_depth({std::nan(""), true}, TimePoint{1s});  // NaN is no reading, whatever its flag says
    EXPECT_TRUE(c.request_mode(Mode::DepthHold, TimePoint{1s}).has_value());
    c.on_depth({1.0, true}, TimePoint{1s});
    EXPECT_FALSE(c.request_mode(Mode::DepthHold, TimePoint{1s}).has_value());
    EXPECT_EQ(c.status().mode, Mode::DepthHold);
    // Stabilize holds both: the heading is missing.
    EXPECT_EQ(c.request_mode(Mode::Stabilize, TimePoint{1s}).value_or(""),
              "heading hold needs a fresh, valid heading: no sensing/attitude yet");
    EXPECT_EQ(c.status().mode, Mode::DepthHold);
    c.on_heading({0.5, 0, true}, TimePoint{1s});
    EXPECT_FALSE(c.request_mode(Mode::Stabilize, TimePoint{1s}).has_value());
    EXPECT_THAT(c.request_mode(static_cast<Mode>(7), TimePoint{1s}).value_or(""), ::testing::HasSubstr("unknown mode 7"));
    EXPECT_FALSE(c.request_mode(Mode::Manual, TimePoint{1s}).has_value());
    EXPECT_EQ(c.status().last_refusal, "");
}

// Heave effort on the four vertical thrusters (frame order 2..5), as the allocator gave it.
double vertical(const Outputs& o) { return (o.efforts[2] + o.efforts[3] + o.efforts[4] + o.efforts[5]) / 4; }

TEST_F(ControllerTest, InDepthHoldTheHeaveStickMovesTheTargetNotTheThrust) {
    auto c = armed_at(TimePoint{0});
    c.on_depth({1.0, true}, TimePoint{0});
    ASSERT_FALSE(c.request_mode(Mode::DepthHold, TimePoint{0}).has_value());
    EXPECT_EQ(c.status().depth_target_m, 1.0);
    TimePoint t{0};
    Outputs o;
    for (int i = 0; i < 50; ++i) {  // one second of half heave stick down, the vehicle still at 1 m
        t += period_;
        c.on_pilot_input(PilotInput{0, 0, 0.5, 0, 1.0, Source::Topside, static_cast<std::uint32_t>(i + 2)}, t);
        c.on_depth({1.0, true}, t);
        o = c.update(t);
    }
    EXPECT_NEAR(*c.status().depth_target_m, 1.25, 1e-6);  // half of 0.5 m/s for 1 s
    EXPECT_NEAR(*c.status().depth_error_m, 0.25, 1e-6);
    EXPECT_GT(vertical(o), 0.0);  // pushing down toward the target
    // In MANUAL the same stick is the thrust.
    ASSERT_FALSE(c.request_mode(Mode::Manual, t).has_value());
    t += period_;
    c.on_pilot_input(PilotInput{0, 0, 0.5, 0, 1.0, Source::Topside, 100}, t);
    EXPECT_NEAR(vertical(c.update(t)), 0.5, 1e-9);
    EXPECT_FALSE(c.status().depth_target_m.has_value());
}

TEST_F(ControllerTest, InDepthHoldTheThrustIsTheHoldsOutputWhateverTheStick) {
    params_.hold.depth.pid = {0, 0, 0, 1.0, 0.5};  // a hold that asks for nothing
    auto c = armed_at(TimePoint{0});
    c.on_depth({1.0, true}, TimePoint{0});
    ASSERT_FALSE(c.request_mode(Mode::DepthHold, TimePoint{0}).has_value());
    TimePoint t{0};
    Outputs o;
    for (int i = 0; i < 25; ++i) {
        t += period_;
        c.on_pilot_input(PilotInput{0, 0, 1.0, 0, 1.0, Source::Topside, static_cast<std::uint32_t>(i + 2)}, t);
        c.on_depth({1.0, true}, t);
        o = c.update(t);
    }
    EXPECT_DOUBLE_EQ(vertical(o), 0.0);                    // full stick down, no thrust ...
    EXPECT_NEAR(*c.status().depth_target_m, 1.25, 1e-9);  // ... the target moved instead
}

TEST_F(ControllerTest, AModeRequestsTargetsStepTheHoldsAndStayAfterTheNextSteps) {
    auto c = armed_at(TimePoint{0});
    c.on_depth({1.0, true}, TimePoint{0});
    c.on_heading({0.5, 0, true}, TimePoint{0});
    ASSERT_FALSE(c.request_mode(Mode::Stabilize, TimePoint{0}, {}, HoldTargets{1.5, -0.5}).has_value());
    EXPECT_EQ(c.status().depth_target_m, 1.5);
    EXPECT_EQ(c.status().depth_error_m, 0.5);
    EXPECT_EQ(c.status().heading_target_rad, -0.5);
    EXPECT_EQ(c.status().heading_error_rad, -1.0);
    TimePoint t{0};
    Outputs o;
    for (int i = 0; i < 10; ++i) {  // centred sticks, the vehicle still at 1 m, heading 0.5
        t += period_;
        c.on_pilot_input(PilotInput{0, 0, 0, 0, 1.0, Source::Topside, static_cast<std::uint32_t>(i + 2)}, t);
        c.on_depth({1.0, true}, t);
        c.on_heading({0.5, 0, true}, t);
        o = c.update(t);
    }
    EXPECT_EQ(c.status().depth_target_m, 1.5);  // not engaged again at the depth of the first step
    EXPECT_EQ(c.status().heading_target_rad, -0.5);
    EXPECT_GT(vertical(o), 0.0);  // down toward 1.5 m
    // A held axis takes a new target without a mode change.
    ASSERT_FALSE(c.request_mode(Mode::Stabilize, t, {}, HoldTargets{2.0, std::nullopt}).has_value());
    EXPECT_EQ(c.status().depth_target_m, 2.0);
    EXPECT_EQ(c.status().heading_target_rad, -0.5);
}

TEST_F(ControllerTest, AModeRequestsTargetOutsideTheLimitsOrOnAnUnheldAxisOrDisarmedIsRefused) {
    auto c = armed_at(TimePoint{0});
    c.on_depth({1.0, true}, TimePoint{0});
    c.on_heading({0.5, 0, true}, TimePoint{0});
    EXPECT_EQ(c.request_mode(Mode::DepthHold, TimePoint{0}, {}, HoldTargets{0.05, std::nullopt}).value_or(""),
              "depth target 0.05 m outside [0.1, 10] m");
    EXPECT_EQ(c.request_mode(Mode::DepthHold, TimePoint{0}, {}, HoldTargets{11.0, std::nullopt}).value_or(""),
              "depth target 11 m outside [0.1, 10] m");
    EXPECT_THAT(c.request_mode(Mode::DepthHold, TimePoint{0}, {}, HoldTargets{std::nan(""), std::nullopt}).value_or(""),
                ::testing::HasSubstr("outside"));
    EXPECT_EQ(c.request_mode(Mode::HeadingHold, TimePoint{0}, {}, HoldTargets{std::nullopt, std::nan("")}).value_or(""),
              "heading target is not a number");
    EXPECT_EQ(c.request_mode(Mode::HeadingHold, TimePoint{0}, {}, HoldTargets{1.0, std::nullopt}).value_or(""),
              "a depth target needs depth-hold or stabilize");
    EXPECT_EQ(c.request_mode(Mode::DepthHold, TimePoint{0}, {}, HoldTargets{std::nullopt, 1.0}).value_or(""),
              "a heading target needs heading-hold or stabilize");
    EXPECT_EQ(c.status().mode, Mode::Manual);  // nothing refused changed the mode
    c.disarm();
    EXPECT_EQ(c.request_mode(Mode::DepthHold, TimePoint{0}, {}, HoldTargets{1.5, std::nullopt}).value_or(""),
              "a hold's target is set while armed (arming holds where the vehicle is)");
    EXPECT_EQ(c.status().mode, Mode::Manual);
}

TEST_F(ControllerTest, LosingTheDepthWhileHoldingDropsToManualAtOnceWithASafetyEvent) {
    auto c = armed_at(TimePoint{0});
    c.on_depth({1.0, true}, TimePoint{0});
    ASSERT_FALSE(c.request_mode(Mode::DepthHold, TimePoint{0}).has_value());
    TimePoint t{0};
    for (int i = 0; i < 10; ++i) {  // sensing/depth stops after 0.2 s; the pilot keeps flying
        t += period_;
        c.on_pilot_input(PilotInput{0, 0, 0, 0, 1.0, Source::Topside, static_cast<std::uint32_t>(i + 2)}, t);
        c.update(t);
    }
    EXPECT_EQ(c.status().mode, Mode::DepthHold);
    Mode mode = Mode::DepthHold;
    TimePoint dropped{0};
    for (int i = 0; i < 30 && mode == Mode::DepthHold; ++i) {
        t += period_;
        c.on_pilot_input(PilotInput{0, 0, 0, 0, 1.0, Source::Topside, static_cast<std::uint32_t>(i + 20)}, t);
        c.update(t);
        mode = c.status().mode;
        dropped = t;
    }
    EXPECT_EQ(mode, Mode::Manual);
    EXPECT_EQ(dropped, TimePoint{520ms});  // the first cycle past 0.5 s without a reading
    ASSERT_TRUE(c.status().last_event.has_value());
    EXPECT_EQ(c.status().last_event->reason, FailsafeReason::SensingLost);
    EXPECT_FALSE(c.status().last_event->disarmed);
    EXPECT_EQ(c.status().last_event->detail, "sensing/depth 0.5 s old: DEPTH_HOLD to MANUAL");
    EXPECT_TRUE(c.status().armed);
    // An invalid reading drops a heading hold the same way.
    c.on_heading({1.0, 0, true}, t);
    ASSERT_FALSE(c.request_mode(Mode::HeadingHold, t).has_value());
    c.on_heading({1.0, 0, false}, t + period_);
    c.update(t + period_);
    EXPECT_EQ(c.status().mode, Mode::Manual);
    EXPECT_EQ(c.status().last_event->detail, "sensing/attitude invalid: HEADING_HOLD to MANUAL");
    EXPECT_LE(c.status().last_event->detail.size(), 64u);  // the IDL's string<64>
}

TEST_F(ControllerTest, ASensorLostWhileDisarmedKeepsTheEventThatDisarmed) {
    auto c = armed_at(TimePoint{0});
    c.on_depth({1.0, true}, TimePoint{0});
    ASSERT_FALSE(c.request_mode(Mode::DepthHold, TimePoint{0}).has_value());
    c.update(TimePoint{0});
    c.update(TimePoint{2s});  // the loop stood still (the process froze): disarmed, depth stale too
    EXPECT_FALSE(c.status().armed);
    EXPECT_EQ(c.status().mode, Mode::Manual);
    EXPECT_EQ(c.status().last_event->reason, FailsafeReason::ControlStall);
}

TEST_F(ControllerTest, AHoldBypassedBySurfacingStartsAgainWhereTheVehicleIs) {
    auto c = armed_at(TimePoint{0});
    c.on_depth({2.0, true}, TimePoint{0});
    ASSERT_FALSE(c.request_mode(Mode::DepthHold, TimePoint{0}).has_value());
    TimePoint t{0};
    std::uint32_t seq = 2;
    const auto step = [&](double depth, double surge) {
        t += period_;
        c.on_pilot_input(PilotInput{surge, 0, 0, 0, 1.0, Source::Topside, seq++}, t);
        c.on_depth({depth, true}, t);
        return c.update(t);
    };
    step(2.0, 0);
    // A leak: propulsion surfaces; at 0.5 m the pilot overrides it (centred, then flying ahead).
    c.set_safety(SafetyDemand{SafetyAction::Surface, SafetyCondition::Leak, "leak detected (hull): surfacing"}, 1.0, 0.8, t);
    for (int i = 0; i < 10; ++i) step(2.0 - 0.15 * i, 0);
    step(0.5, 0.5);  // overrides from the next cycle on
    const auto o = step(0.5, 0.5);
    ASSERT_GT(o.efforts[0], 0.0);  // the pilot drives again
    EXPECT_NEAR(*c.status().depth_target_m, 0.5, 1e-9);  // not back down to 2 m
    EXPECT_LT(std::abs(vertical(o)), 0.2);
}

TEST_F(ControllerTest, PilotLossInAHoldIsNeutralThenDisarmUnlessConfigHoldsTheDepth) {
    for (const bool hold_on_loss : {false, true}) {
        SCOPED_TRACE(hold_on_loss ? "hold_depth_on_pilot_loss" : "default");
        params_.hold.hold_depth_on_pilot_loss = hold_on_loss;
        auto c = armed_at(TimePoint{0});
        c.on_depth({1.0, true}, TimePoint{0});
        ASSERT_FALSE(c.request_mode(Mode::DepthHold, TimePoint{0}).has_value());
        TimePoint t{0};
        Outputs at_1s;
        Outputs at_3s;
        for (int i = 1; i <= 160; ++i) {  // the pilot is silent from 0; the vehicle sinks to 1.2 m
            t += period_;
            c.on_depth({1.2, true}, t);
            const auto o = c.update(t);
            if (t == TimePoint{1s}) at_1s = o;
            if (t == TimePoint{3200ms}) at_3s = o;
        }
        if (hold_on_loss) {
            EXPECT_LT(vertical(at_1s), 0.0);  // still holding 1 m: pushing up
            EXPECT_THAT(c.status().last_event->detail, ::testing::HasSubstr("disarmed"));
        } else {
            EXPECT_TRUE(all_neutral(at_1s));
        }
        EXPECT_FALSE(at_3s.armed);  // the disarm at 3 s keeps its priority
        EXPECT_TRUE(all_neutral(at_3s));
    }
}

TEST_F(ControllerTest, HoldingDepthOnPilotLossIsShownInStatus) {
    params_.hold.hold_depth_on_pilot_loss = true;
    auto c = armed_at(TimePoint{0});
    c.on_depth({1.0, true}, TimePoint{0});
    ASSERT_FALSE(c.request_mode(Mode::DepthHold, TimePoint{0}).has_value());
    for (TimePoint t = period_; t <= TimePoint{1s}; t += period_) {  // the pilot silent from 0
        c.on_depth({1.0, true}, t);
        c.update(t);
    }
    EXPECT_TRUE(c.status().holding_depth_on_pilot_loss);
    EXPECT_EQ(c.status().last_event->detail, "pilot input lost for 0.5 s: holding depth, rest neutral");
}

TEST_F(ControllerTest, OnlyThePilotInControlArmsOrChangesTheModeAndAnyoneDisarms) {
    auto c = make();
    c.on_pilot_input(centred(), TimePoint{0});
    const Requester other{false, "TOPSIDE 'tritonz-teleop' (strength 40)"};
    EXPECT_EQ(c.arm(TimePoint{0}, other).value_or(""),
              "another pilot is in control: TOPSIDE 'tritonz-teleop' (strength 40); arm from it");
    EXPECT_FALSE(c.status().armed);
    EXPECT_EQ(c.request_mode(Mode::Manual, TimePoint{0}, other).value_or(""),
              "another pilot is in control: TOPSIDE 'tritonz-teleop' (strength 40); change the mode from it");
    EXPECT_FALSE(c.arm(TimePoint{0}).has_value());  // the pilot in control
    c.disarm();  // from anyone: disarm takes no requester
    EXPECT_FALSE(c.status().armed);
    // Once the input has timed out nobody drives, and the other source's mode request is granted;
    // its arm is refused for the want of live input, not for someone else's control.
    const TimePoint later = TimePoint{0} + params_.pilot_timeout + 1ms;
    EXPECT_FALSE(c.request_mode(Mode::Manual, later, other).has_value());
    EXPECT_THAT(c.arm(later, other).value_or(""), ::testing::HasSubstr("no live pilot input"));
}

TEST_F(ControllerTest, UnknownSourceIsRejected) {
    auto c = armed_at(TimePoint{0});
    auto in = forward();
    in.source_known = false;
    EXPECT_FALSE(c.on_pilot_input(in, TimePoint{1ms}));
    EXPECT_EQ(c.status().rejected_commands, 1u);
}

TEST_F(ControllerTest, FreshInputBeforeDisarmResumesControl) {
    auto c = armed_at(TimePoint{0});
    loop_until(c, TimePoint{0}, TimePoint{0} + params_.pilot_timeout + period_);
    ASSERT_TRUE(c.status().failsafe_active);
    EXPECT_EQ(c.arm(TimePoint{0} + params_.pilot_timeout + period_).value_or(""),
              "no live pilot input: start a pilot source (tritonz teleop) first");
    const TimePoint back{1s};
    c.on_pilot_input(forward(), back);
    const auto o = c.update(back);
    EXPECT_FALSE(c.status().failsafe_active);
    EXPECT_FALSE(all_neutral(o));
}

// A frozen process (SIGSTOP outside systemd, a starved loop) thaws with the pilot's queued
// commands delivered at once, each stamped with the thaw as its arrival: none may be flown.
TEST_F(ControllerTest, ALoopThatStoodStillDisarmsInsteadOfFlyingWhatQueuedUp) {
    auto c = armed_at(TimePoint{0});
    c.on_pilot_input(forward(), TimePoint{0});
    ASSERT_FALSE(all_neutral(loop_until(c, TimePoint{0}, TimePoint{100ms})));
    const TimePoint thaw = TimePoint{100ms} + 2s;
    c.on_pilot_input(forward(7), thaw);  // sent before the freeze, arrives "now"
    const auto o = c.update(thaw);
    EXPECT_FALSE(o.armed);
    EXPECT_TRUE(all_neutral(o));
    ASSERT_TRUE(c.status().last_event.has_value());
    EXPECT_EQ(c.status().last_event->reason, FailsafeReason::ControlStall);
    EXPECT_TRUE(c.status().last_event->disarmed);
    EXPECT_EQ(c.status().last_event->detail, "control loop stood still for 2.0 s (frozen or starved): disarmed");
    // Flying again is the pilot's decision, from a centred stick.
    EXPECT_EQ(c.arm(thaw).value_or(""), "pilot input is not centred");
}

TEST_F(ControllerTest, ALateCycleWithinThePilotTimeoutIsNoStall) {
    auto c = armed_at(TimePoint{0});
    c.on_pilot_input(forward(), TimePoint{0});
    loop_until(c, TimePoint{0}, TimePoint{100ms});
    const TimePoint late = TimePoint{100ms} + params_.pilot_timeout - tick_;
    c.on_pilot_input(forward(3), late);
    const auto o = c.update(late);
    EXPECT_TRUE(o.armed);
    EXPECT_FALSE(all_neutral(o));
    EXPECT_FALSE(c.status().last_event.has_value());
}

TEST_F(ControllerTest, InvalidCommandsAreCountedAndNeverApplied) {
    auto c = armed_at(TimePoint{0});
    c.on_pilot_input(forward(), TimePoint{0});
    const auto before = c.update(TimePoint{1ms});
    for (const PilotInput bad : {PilotInput{std::nan(""), 0, 0, 0, 1, Source::Topside, 9},
                                 PilotInput{0, 0, 0, INFINITY, 1, Source::Topside, 9},
                                 PilotInput{-1.5, 0, 0, 0, 1, Source::Topside, 9},
                                 PilotInput{0, 0, 0, 0, 2.0, Source::Topside, 9},
                                 PilotInput{0, 0, 0, 0, std::nan(""), Source::Topside, 9}}) {
        EXPECT_FALSE(c.on_pilot_input(bad, TimePoint{2ms}));
    }
    EXPECT_EQ(c.status().rejected_commands, 5u);
    const auto after = c.update(TimePoint{3ms});
    EXPECT_EQ(after.pwm_us, before.pwm_us);
    EXPECT_EQ(after.command_seq, 2u);
    // Rejected input does not keep the link alive: the failsafe still comes.
    EXPECT_TRUE(all_neutral(c.update(TimePoint{0} + params_.pilot_timeout + period_)));
}

TEST_F(ControllerTest, SlewLimitRampsUpButNeutralIsImmediate) {
    params_.slew_per_s = 2.0;  // full effort takes 0.5 s
    auto c = armed_at(TimePoint{0});
    const auto port = static_cast<std::size_t>(frame_.index_of("h_port"));
    c.on_pilot_input(forward(), TimePoint{0});
    c.update(TimePoint{0});
    EXPECT_NEAR(c.update(TimePoint{100ms}).efforts[port], 0.2, 1e-9);
    EXPECT_NEAR(c.update(TimePoint{200ms}).efforts[port], 0.4, 1e-9);
    EXPECT_NEAR(c.update(TimePoint{400ms}).efforts[port], 0.8, 1e-9);
    c.disarm();
    EXPECT_TRUE(all_neutral(c.update(TimePoint{410ms})));
}

TEST_F(ControllerTest, SwayCommandIsReportedAsUnachievable) {
    auto c = armed_at(TimePoint{0});
    c.on_pilot_input(PilotInput{0, 1, 0, 0, 1, Source::Handheld, 5}, TimePoint{0});
    const auto o = c.update(TimePoint{0});
    EXPECT_TRUE(c.status().unachievable_requested);
    EXPECT_TRUE(all_neutral(o));
    EXPECT_EQ(c.status().active_source, Source::Handheld);
}

TEST(ControllerConfig, BadValuesAreRejectedWithTheirKey) {
    const Frame f = load_frame_file(std::string(TRITONZ_DEPLOY_DIR) + "/config/frame.yaml");
    auto err = [&](const std::string& yaml) {
        try {
            const auto root = ConfigSection::from_string(yaml, "p.yaml");
            load_controller_params(root, f);
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("<no error>");
    };
    EXPECT_THAT(err("control: {pilot_timeout_s: 5}\n"), ::testing::HasSubstr("control.pilot_timeout_s: must be between 0.1 and 3"));
    EXPECT_THAT(err("control: {pilot_timeout_s: 1, disarm_timeout_s: 0.5}\n"), ::testing::HasSubstr("must be longer"));
    EXPECT_THAT(err("thrusters: [{name: h_port, channel: 0}]\n"), ::testing::HasSubstr("has no channel"));
    EXPECT_THAT(err("thrusters: [{name: h_nope, channel: 0}]\n"), ::testing::HasSubstr("is not a thruster of frame"));
    EXPECT_THAT(err("pwm: {min_us: 1600}\n"), ::testing::HasSubstr("strictly between"));
}

}  // namespace
}  // namespace tritonz::propulsion
