// Depth and heading hold (hold_control.hpp) on a fake clock: the PID's limits, anti-windup and
// derivative on measurement, the holds' stick rules, depth limits, the learnt buoyancy, and the
// heading error taken the short way round.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tritonz/propulsion/hold_control.hpp"

namespace tritonz::propulsion {
namespace {

using namespace std::chrono_literals;
constexpr double kPi = std::numbers::pi;
constexpr Duration kStep = 50ms;  // propulsion's 20 Hz control step

TEST(HoldControl, WrapPiKeepsAnglesInMinusPiToPi) {
    EXPECT_NEAR(wrap_pi(1.5 * kPi), -0.5 * kPi, 1e-12);
    EXPECT_NEAR(wrap_pi(-1.5 * kPi), 0.5 * kPi, 1e-12);
    EXPECT_NEAR(wrap_pi(2 * kPi + 0.1), 0.1, 1e-12);
    EXPECT_NEAR(wrap_pi(-kPi), kPi, 1e-12);
    EXPECT_NEAR(wrap_pi(kPi), kPi, 1e-12);
    EXPECT_EQ(wrap_pi(0.0), 0.0);
}

TEST(HoldControl, PidOutputStaysWithinItsLimit) {
    Pid pid({2.0, 0, 0, 1.0, 0.5});
    EXPECT_DOUBLE_EQ(pid.update(0.25, 0, kStep), 0.5);
    EXPECT_DOUBLE_EQ(pid.update(3.0, 0, kStep), 1.0);
    EXPECT_DOUBLE_EQ(pid.update(-3.0, 0, kStep), -1.0);
}

TEST(HoldControl, PidDerivativeActsOnTheMeasurementSoATargetStepGivesNoKick) {
    Pid pid({0, 0, 0.5, 1.0, 0.5});
    EXPECT_DOUBLE_EQ(pid.update(0.0, 0, kStep), 0.0);
    EXPECT_DOUBLE_EQ(pid.update(1.0, 0, kStep), 0.0);   // the target stepped: the error jumped
    EXPECT_DOUBLE_EQ(pid.update(1.0, 0.4, kStep), -0.2);  // the vehicle moves: damped
}

TEST(HoldControl, PidDoesNotWindUpWhileItsOutputIsAtTheLimit) {
    Pid pid({0.5, 0.5, 0, 1.0, 10.0});
    for (int i = 0; i < 200; ++i) {  // 10 s stuck against a large error
        EXPECT_DOUBLE_EQ(pid.update(4.0, 0, kStep), 1.0);
    }
    EXPECT_DOUBLE_EQ(pid.integral_term(), 0.0);
    // The error reverses: the output follows at once, not after unwinding ten seconds.
    EXPECT_LT(pid.update(-0.5, 0, kStep), 0.0);
}

TEST(HoldControl, PidIntegralTermIsBounded) {
    Pid pid({0, 1.0, 0, 1.0, 0.3});
    for (int i = 0; i < 2000; ++i) {
        pid.update(0.1, 0, kStep);
    }
    EXPECT_DOUBLE_EQ(pid.integral_term(), 0.3);
    EXPECT_DOUBLE_EQ(pid.update(0.0, 0, kStep), 0.3);
}

TEST(HoldControl, PidIgnoresANonFiniteReadingWithoutLosingItsState) {
    Pid pid({1.0, 1.0, 0, 1.0, 0.5});
    for (int i = 0; i < 4; ++i) {
        pid.update(0.5, 0, kStep);
    }
    const double integral = pid.integral_term();
    EXPECT_DOUBLE_EQ(pid.update(std::nan(""), 0, kStep, 0.1), 0.1);  // the feed-forward alone
    EXPECT_DOUBLE_EQ(pid.update(0.1, INFINITY, kStep), 0.0);
    EXPECT_DOUBLE_EQ(pid.integral_term(), integral);
}

TEST(HoldControl, RateEstimateFollowsARamp) {
    RateEstimate rate(150ms);
    TimePoint t{0};
    for (int i = 0; i < 40; ++i, t += kStep) {
        rate.update(1.0 + 0.5 * to_seconds(t), t);  // sinking at 0.5 m/s
    }
    EXPECT_NEAR(rate.rate(), 0.5, 1e-4);  // 2 s is 13 time constants
}

// A small ROV in heave: 15 kg with added mass, 40 N of thrust at full effort, quadratic drag, and
// 4 N of net buoyancy (it rises when left alone): it needs a heave effort of +0.1 to stay put.
struct HeavePlant {
    double depth = 1.0, speed = 0;
    void step(double effort, Duration dt) {
        const double force = 40.0 * effort - 4.0 - 30.0 * speed * std::abs(speed);
        speed += force / 15.0 * to_seconds(dt);
        depth += speed * to_seconds(dt);
    }
};

TEST(HoldControl, DepthHoldLearnsTheBuoyancyAndHoldsTheDepth) {
    DepthHoldParams soft;  // gains soft enough for the drift before the learning to show
    soft.pid = {2.0, 0.4, 1.5, 1.0, 0.5};
    DepthHold hold(soft);
    HeavePlant rov;
    TimePoint t{0};
    hold.engage(rov.depth, t);
    double worst_first = 0;
    for (int i = 0; i < 60 * 20; ++i) {  // a minute
        t += kStep;
        rov.step(hold.update(rov.depth, t, 0, t), kStep);
        if (i < 5 * 20) worst_first = std::max(worst_first, std::abs(rov.depth - 1.0));
    }
    EXPECT_NEAR(rov.depth, 1.0, 0.01);
    EXPECT_NEAR(hold.feed_forward(), 0.1, 0.02);  // learnt: 4 N of 40
    // The next hold starts from it: the vehicle barely moves when engaged.
    hold.engage(rov.depth, t);
    double worst_again = 0;
    for (int i = 0; i < 5 * 20; ++i) {
        t += kStep;
        rov.step(hold.update(rov.depth, t, 0, t), kStep);
        worst_again = std::max(worst_again, std::abs(rov.depth - 1.0));
    }
    EXPECT_GT(worst_first, 0.03);
    EXPECT_LT(worst_again, worst_first / 3);
}

TEST(HoldControl, DepthHoldRateComesFromTheReadingsTimesNotTheSteps) {
    DepthHoldParams p;
    p.pid = {0, 0, 1.0, 1.0, 0.5};  // the derivative alone
    DepthHold hold(p);
    hold.engage(1.0, TimePoint{0});
    // 25 Hz readings of a vehicle sinking at 0.1 m/s, the control loop at 50 Hz: each reading is
    // used twice, and a 300 ms gap follows; the rate stays near 0.1 m/s throughout.
    double worst = 0;
    TimePoint reading_at{0};
    for (int step = 1; step <= 60; ++step) {
        const TimePoint now{std::chrono::milliseconds(20 * step)};
        const bool gap = step > 30 && step < 45;
        if (!gap && step % 2 == 0) reading_at = now;
        const double depth = 1.0 + 0.1 * to_seconds(reading_at);
        worst = std::max(worst, std::abs(hold.update(depth, reading_at, 0, now)));
    }
    EXPECT_LT(worst, 0.11);  // kd 1 times 0.1 m/s, not a spike of 0.1 m in one step
}

TEST(HoldControl, DepthHoldStickMovesTheTargetAndCentringHoldsTheDepthReached) {
    DepthHold hold({});
    HeavePlant rov;
    TimePoint t{0};
    hold.engage(rov.depth, t);
    for (int i = 0; i < 20; ++i) {  // one second of full stick down
        t += kStep;
        rov.step(hold.update(rov.depth, t, 1.0, t), kStep);
    }
    EXPECT_NEAR(hold.target_m(), 1.5, 1e-9);  // 0.5 m/s at full stick
    t += kStep;
    hold.update(rov.depth, t, 0.0, t);
    EXPECT_DOUBLE_EQ(hold.target_m(), rov.depth);  // released: where it is now
}

TEST(HoldControl, DepthHoldTargetStaysBetweenTheSurfaceMarginAndTheMaximumDepth) {
    DepthHoldParams p;
    p.surface_margin_m = 0.2;
    p.max_depth_m = 2.0;
    DepthHold hold(p);
    TimePoint t{0};
    hold.engage(0.05, t);  // engaged at the surface
    EXPECT_DOUBLE_EQ(hold.target_m(), 0.2);
    for (int i = 0; i < 100; ++i) {
        t += kStep;
        hold.update(0.3, t, -1.0, t);  // full stick up
    }
    EXPECT_DOUBLE_EQ(hold.target_m(), 0.2);
    for (int i = 0; i < 200; ++i) {
        t += kStep;
        hold.update(1.0, t, 1.0, t);
    }
    EXPECT_DOUBLE_EQ(hold.target_m(), 2.0);
    t += kStep;
    hold.update(2.4, t, 0.0, t);  // released below the limit
    EXPECT_DOUBLE_EQ(hold.target_m(), 2.0);
}

TEST(HoldControl, HeadingHoldTurnsTheShortWayAcrossSouth) {
    HeadingHold hold({});
    TimePoint t{0};
    const double deg = kPi / 180;
    hold.engage(179 * deg, t);
    t += kStep;
    // At -179 degrees (181 clockwise) the way back to 179, across south, is 2 degrees anticlockwise.
    EXPECT_LT(hold.update(-179 * deg, 0, 0, t), 0.0);
    EXPECT_NEAR(hold.error_rad(), -2 * deg, 1e-9);
}

TEST(HoldControl, HeadingHoldStickTurnsTheTargetAndCentringHoldsTheHeadingReached) {
    HeadingHold hold({});
    TimePoint t{0};
    hold.engage(3.0, t);
    for (int i = 0; i < 10; ++i) {  // half a second of half stick clockwise, across +-pi
        t += kStep;
        hold.update(3.0, 0, 0.5, t);
    }
    EXPECT_NEAR(hold.target_rad(), wrap_pi(3.0 + 0.25), 1e-9);
    t += kStep;
    hold.update(-3.1, 0, 0.0, t);
    EXPECT_DOUBLE_EQ(hold.target_rad(), -3.1);
}

}  // namespace
}  // namespace tritonz::propulsion
