// The gripper logic against a fake clock: speed limit, end stops, press-and-hold, the force limit
// and stall detection with feedback, and resuming a servo's pulse after a restart.
#include <gtest/gtest.h>

#include "tritonz/hardware/fake_pca9685.hpp"
#include "tritonz/manipulation/gripper_controller.hpp"
#include "tritonz/manipulation/servo_output.hpp"

namespace tritonz::manipulation {
namespace {

using namespace std::chrono_literals;

GripperParams params() {
    GripperParams p;  // closed 1100, open 1900, 0.5/s, force limit 100 us, timeout 0.5 s, stall 0.3 s
    return p;
}

GripperCommandIn cmd(Action a, double position = 0, double speed = 0) { return {a, position, speed, 1}; }

// Holds the command for `d` at 20 Hz, stepping the controller every 10 ms.
void hold(GripperController& g, const GripperCommandIn& c, TimePoint& t, Duration d) {
    for (Duration e{0}; e < d; e += 10ms) {
        if (e % 50ms == Duration{0}) {
            g.on_command(c, t);
        }
        t += 10ms;
        g.update(t);
    }
}

TEST(Gripper, ClosesNoFasterThanTheSpeedLimitAndStopsAtTheEndStop) {
    GripperController g(params());  // starts open
    TimePoint t{0};
    hold(g, cmd(Action::Close), t, 1000ms);
    EXPECT_NEAR(g.status().position, 0.5, 0.02);  // 0.5 per second
    EXPECT_TRUE(g.status().moving);
    hold(g, cmd(Action::Close), t, 1500ms);
    EXPECT_DOUBLE_EQ(g.status().position, 0.0);
    EXPECT_EQ(g.status().pulse_us, 1100);  // never past the closed end stop
    EXPECT_TRUE(g.status().at_end_stop);
    EXPECT_FALSE(g.status().moving);
}

TEST(Gripper, SpeedIsAFractionOfTheLimit) {
    GripperController g(params());
    TimePoint t{0};
    hold(g, cmd(Action::Close, 0, 0.5), t, 1000ms);
    EXPECT_NEAR(g.status().position, 0.75, 0.02);
}

TEST(Gripper, HoldsWhereItIsWhenCommandsStop) {
    GripperController g(params());
    TimePoint t{0};
    hold(g, cmd(Action::Close), t, 600ms);
    const double where = g.status().position;
    const auto pulse = g.status().pulse_us;
    for (int i = 0; i < 300; ++i) {  // 3 s of silence
        t += 10ms;
        g.update(t);
    }
    EXPECT_NEAR(g.status().position, where, 0.5 * 0.5 + 1e-9);  // moved at most for the timeout
    EXPECT_EQ(g.status().source, 0);
    EXPECT_FALSE(g.status().moving);
    const auto held = g.status().pulse_us;
    EXPECT_LE(held, pulse);
    t += 10s;
    g.update(t);
    EXPECT_EQ(g.status().pulse_us, held);  // and keeps that pulse: it never lets go
}

TEST(Gripper, StopHoldsAtOnce) {
    GripperController g(params());
    TimePoint t{0};
    hold(g, cmd(Action::Close), t, 400ms);
    const double where = g.status().commanded;
    hold(g, cmd(Action::Stop), t, 1000ms);
    EXPECT_NEAR(g.status().commanded, where, 1e-9);
}

TEST(Gripper, GoesToAPosition) {
    GripperController g(params());
    TimePoint t{0};
    hold(g, cmd(Action::Position, 0.3), t, 3000ms);
    EXPECT_NEAR(g.status().position, 0.3, 1e-9);
    EXPECT_EQ(g.status().pulse_us, 1340);
}

TEST(Gripper, RejectsNanOutOfRangeAndUnknownActions) {
    GripperController g(params());
    TimePoint t{0};
    EXPECT_FALSE(g.on_command(cmd(Action::Position, std::nan("")), t));
    EXPECT_FALSE(g.on_command(cmd(Action::Position, 1.5), t));
    EXPECT_FALSE(g.on_command(cmd(Action::Close, 0, -0.1), t));
    EXPECT_FALSE(g.on_command(cmd(static_cast<Action>(9)), t));
    EXPECT_EQ(g.status().rejected_commands, 4u);
    t += 1s;
    g.update(t);
    EXPECT_DOUBLE_EQ(g.status().position, 1.0);  // nothing applied
}

TEST(Gripper, WithFeedbackNeverPressesMoreThanTheForceLimitAndReportsTheStall) {
    GripperController g(params());
    TimePoint t{0};
    double jaws = 1.0;
    const double object = 0.4;
    for (int i = 0; i < 400; ++i) {  // 4 s holding close; the jaws follow, until the object
        if (i % 5 == 0) {
            g.on_command(cmd(Action::Close), t);
        }
        jaws = std::max(object, std::min(jaws, g.status().commanded));
        g.on_feedback(jaws, t);
        t += 10ms;
        g.update(t);
    }
    const double limit = 100.0 / 800.0;
    EXPECT_NEAR(g.status().commanded, object - limit, 1e-6);
    EXPECT_EQ(g.status().pulse_us, 1100 + static_cast<int>(std::lround((object - limit) * 800)));
    EXPECT_TRUE(g.status().stalled);
    EXPECT_DOUBLE_EQ(g.status().position, object);
    // Commands stop: it keeps pressing exactly as hard, and stays stalled.
    for (int i = 0; i < 200; ++i) {
        g.on_feedback(jaws, t);
        t += 10ms;
        g.update(t);
    }
    EXPECT_NEAR(g.status().commanded, object - limit, 1e-6);
    EXPECT_TRUE(g.status().stalled);
    // Opening lets go and clears the stall.
    hold(g, cmd(Action::Open), t, 500ms);
    EXPECT_FALSE(g.status().stalled);
}

TEST(Gripper, NoStallWhileTheJawsStillMove) {
    GripperController g(params());
    TimePoint t{0};
    for (int i = 0; i < 150; ++i) {
        if (i % 5 == 0) {
            g.on_command(cmd(Action::Close), t);
        }
        g.on_feedback(g.status().commanded + 0.01, t);  // jaws lag a little: a free close
        t += 10ms;
        g.update(t);
        EXPECT_FALSE(g.status().stalled) << "at " << i;
    }
}

TEST(Gripper, ResumesTheServosPulseAfterARestart) {
    hardware::FakePca9685Bus bus;
    {
        auto first = make_pca9685_servo(bus, hardware::FakePca9685Bus::kAddress, 6, 1900);
        EXPECT_FALSE(first->resume_pulse().has_value());  // the chip was asleep: nothing to resume
        first->write(1320);                               // holding an object
    }
    auto second = make_pca9685_servo(bus, hardware::FakePca9685Bus::kAddress, 6, 1900);
    ASSERT_TRUE(second->resume_pulse().has_value());
    EXPECT_NEAR(*second->resume_pulse(), 1320, 5);
    GripperController g(params(), second->resume_pulse());
    EXPECT_NEAR(g.status().position, 0.275, 0.01);
    TimePoint t{0};
    t += 5s;
    g.update(t);
    EXPECT_NEAR(g.status().pulse_us, 1320, 5);  // still squeezing: the restart let nothing go
}

TEST(GripperConfig, RejectsEqualPulses) {
    const auto c = ConfigSection::from_string("servo: {closed_us: 1500, open_us: 1500}\n");
    EXPECT_THROW(load_gripper_params(c), ConfigError);
}

}  // namespace
}  // namespace tritonz::manipulation
