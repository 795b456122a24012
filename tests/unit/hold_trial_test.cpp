// The depth and heading trials' analysis, and the default gains against the targets on
// the simulator's physics: propulsion's controller closing the loop through the simulated
// MS5837 and BNO055 at sensing's rates, without DDS (the live trial, `tritonz trial depth`, adds
// the transport; tests/system/hold_trial_test.sh runs it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <fmt/format.h>

#include "hold_trial.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/common/frame.hpp"
#include "tritonz/propulsion/propulsion_controller.hpp"
#include "tritonz/sim/simulator.hpp"

namespace tritonz::cli {
namespace {

using namespace std::chrono_literals;

TEST(HoldTrial, AStepGivesItsOvershootSettlingAndHeldError) {
    // Hold 1.0 from 1.0 (0.02 off at t = 7); at t = 10 the target steps to 1.5: up to 1.57 at
    // t = 13, within 5 cm of it from t = 14 (1.52), 0.03 off at most over the last 3 s.
    std::vector<HoldTrialSample> s;
    for (int i = 0; i < 10; ++i) {
        s.push_back({100.0 + i, 1.0, 1.0 + (i == 7 ? 0.02 : 0.0)});
    }
    const double measured[] = {1.0, 1.3, 1.55, 1.57, 1.52, 1.53, 1.47, 1.5};
    for (int i = 0; i < 8; ++i) {
        s.push_back({110.0 + i, 1.5, measured[i]});
    }
    const auto r = analyze_hold_trial(s, 0.05, false, 3.0);
    ASSERT_EQ(r.phases.size(), 2u);
    EXPECT_DOUBLE_EQ(r.phases[0].to, 1.0);
    EXPECT_NEAR(*r.phases[0].settle_s, 0.0, 1e-9);
    EXPECT_NEAR(r.phases[0].held_max_error.value_or(-1), 0.02, 1e-9);
    const auto& step = r.phases[1];
    EXPECT_DOUBLE_EQ(step.start_s, 10.0);
    EXPECT_DOUBLE_EQ(step.end_s, 17.0);
    EXPECT_DOUBLE_EQ(step.from, 1.0);
    EXPECT_NEAR(step.overshoot, 0.07, 1e-9);
    EXPECT_NEAR(step.overshoot_percent, 14.0, 1e-9);
    ASSERT_TRUE(step.settle_s.has_value());
    EXPECT_NEAR(*step.settle_s, 4.0, 1e-9);  // 1.57 at t = 13 was the last sample outside
    EXPECT_NEAR(step.held_max_error.value_or(-1), 0.03, 1e-9);
    EXPECT_NEAR(step.peak_rate, 0.3, 1e-9);  // 1.0 to 1.3 in the first second
    // Over the last 5 s the approach's 1.57 counts: not a hold yet.
    EXPECT_NEAR(analyze_hold_trial(s, 0.05, false, 5.0).phases[1].held_max_error.value_or(-1), 0.07, 1e-9);
    // A phase shorter than the window has no hold to measure.
    EXPECT_FALSE(analyze_hold_trial(s, 0.05, false, 8.0).phases[1].held_max_error.has_value());
}

TEST(HoldTrial, AStepDownCountsOvershootBelowTheTargetAndAnUnsettledPhaseHasNoSettlingTime) {
    const std::vector<HoldTrialSample> s{{0, 1.5, 1.5}, {1, 1.0, 1.5}, {2, 1.0, 0.9}, {3, 1.0, 1.2}};
    const auto r = analyze_hold_trial(s, 0.05, false);
    ASSERT_EQ(r.phases.size(), 2u);
    EXPECT_NEAR(r.phases[1].overshoot, 0.1, 1e-9);
    EXPECT_NEAR(r.phases[1].overshoot_percent, 20.0, 1e-9);
    EXPECT_FALSE(r.phases[1].settle_s.has_value());
}

TEST(HoldTrial, HeadingsAreComparedTheShortWayRound) {
    // 350 to 80 degrees is 90 clockwise across north; 85 is 5 past it. Back from 80 to 8 (72
    // counter-clockwise): 359 is 9 past 8, 20 is short of it.
    const std::vector<HoldTrialSample> s{{0, 350, 350}, {1, 80, 20}, {2, 80, 85}, {3, 80, 81}, {4, 8, 20}, {5, 8, 359}};
    const auto r = analyze_hold_trial(s, 2.0, true);
    ASSERT_EQ(r.phases.size(), 3u);
    EXPECT_NEAR(r.phases[1].overshoot, 5.0, 1e-9);
    EXPECT_NEAR(r.phases[1].overshoot_percent, 100.0 * 5 / 90, 1e-9);
    EXPECT_NEAR(*r.phases[1].settle_s, 2.0, 1e-9);
    EXPECT_FALSE(r.phases[2].settle_s.has_value());
    EXPECT_NEAR(r.phases[2].overshoot, 9.0, 1e-9);
}

// ---- The default gains on the simulator ----

std::string deploy(const std::string& rel) { return std::string(TRITONZ_DEPLOY_DIR) + "/" + rel; }

struct Step {
    double at_s;  // from the start of the run
    double target;
};

// Arms at the surface in MANUAL, enters the hold with the first step's target, then the others:
// propulsion at 50 Hz, depth read at 25 Hz and attitude at 50 Hz as tritonz-sensing does, one
// control period between a command and the thrusters.
std::vector<HoldTrialSample> run_on_simulator(bool depth, const std::string& scenario, const std::vector<Step>& steps,
                                              double end_s) {
    using propulsion::Mode;
    sim::Simulator sim(sim::load_sim_config(deploy("config/sim.yaml"), scenario.empty() ? "" : deploy(scenario)));
    const Frame frame = load_frame_file(deploy("config/frame.yaml"));
    propulsion::PropulsionController c(
        frame, propulsion::load_controller_params(ConfigSection::load_file(deploy("config/propulsion.yaml")), frame));
    const auto& nav = sim.config().navigation;
    const double per_metre = nav.water_density_kgpm3 * 9.80665;
    std::vector<double> efforts(frame.thrusters.size(), 0.0);
    std::vector<HoldTrialSample> out;
    std::uint32_t seq = 1;
    std::size_t next_step = 0;
    const double step_s = sim.config().step_s;
    long tick = 0;
    const long control_every = std::lround(0.02 / step_s);
    const long depth_every = std::lround(0.04 / step_s);
    double depth_m = 0;
    double heading_deg = 0;
    while (sim.time_s() < end_s) {
        sim.set_efforts(efforts);
        sim.step();
        ++tick;
        const auto reading = sim.navigation().reading();
        if (!reading || tick % control_every != 0) {
            continue;
        }
        const TimePoint now{std::chrono::duration_cast<Duration>(std::chrono::duration<double>(sim.time_s()))};
        if (tick % depth_every == 0) {
            depth_m = (reading->pressure_pa - nav.air_pressure_pa) / per_metre;
            c.on_depth({depth_m, true}, now);
        }
        heading_deg = reading->heading_deg;
        c.on_heading({heading_deg * std::numbers::pi / 180, reading->yaw_rate_dps * std::numbers::pi / 180, true}, now);
        c.on_pilot_input({0, 0, 0, 0, 1.0, propulsion::Source::Topside, seq++}, now);
        if (!c.status().armed) {
            EXPECT_FALSE(c.arm(now).has_value());
        }
        if (next_step < steps.size() && sim.time_s() >= steps[next_step].at_s) {
            propulsion::HoldTargets t;
            (depth ? t.depth_m : t.heading_rad) = depth ? steps[next_step].target : steps[next_step].target * std::numbers::pi / 180;
            EXPECT_FALSE(c.request_mode(depth ? Mode::DepthHold : Mode::HeadingHold, now, {}, t).has_value());
            ++next_step;
        }
        efforts = c.update(now).efforts;
        const auto& st = c.status();
        if (depth && st.depth_target_m) {
            out.push_back({sim.time_s(), *st.depth_target_m, depth_m});
        } else if (!depth && st.heading_target_rad) {
            out.push_back({sim.time_s(), std::fmod(*st.heading_target_rad * 180 / std::numbers::pi + 360, 360), heading_deg});
        }
    }
    return out;
}

void print(const char* what, const HoldTrialResult& r, double tolerance, const char* unit) {
    for (const auto& p : r.phases) {
        std::printf("%s: %.2f -> %.2f %s at %.1f s: overshoot %.3f (%.1f %%), settled %s s (rate bound %.1f s at %.3f %s/s), "
                    "held within %s\n",
                    what, p.from, p.to, unit, p.start_s, p.overshoot, p.overshoot_percent,
                    p.settle_s ? fmt::format("{:.1f}", *p.settle_s).c_str() : "never", rate_bound_s(p, tolerance), p.peak_rate,
                    unit, p.held_max_error ? fmt::format("{:.3f}", *p.held_max_error).c_str() : "-");
    }
}

// The targets (#24): overshoot, settling within the band (or, where the vehicle's fastest
// descent or turn cannot make it in time, settling_allowed_s: 1.8 times the least time that rate allows), and the
// hold over each phase's last 5 s.
void expect_targets(const HoldTrialResult& r, bool depth) {
    const double band = depth ? 0.05 : 2.0;
    ASSERT_EQ(r.phases.size(), 3u);
    ASSERT_TRUE(r.phases[0].held_max_error.has_value());
    EXPECT_LE(*r.phases[0].held_max_error, depth ? 0.03 : 3.0);
    for (int i : {1, 2}) {
        const auto& p = r.phases[i];
        EXPECT_LE(depth ? p.overshoot_percent : p.overshoot, depth ? 10.0 : 5.0) << p.to;
        ASSERT_TRUE(p.settle_s.has_value()) << p.to;
        EXPECT_LE(*p.settle_s, settling_allowed_s(p, band, depth ? 6.0 : 4.0)) << p.to;
        ASSERT_TRUE(p.held_max_error.has_value()) << p.to;
        EXPECT_LE(*p.held_max_error, depth ? 0.03 : 3.0) << p.to;
    }
}

TEST(HoldTrialOnTheSimulator, DepthStepsMeetTheTargetsInStillWaterAndInWaves) {
    for (const std::string scenario : {"", "config/scenarios/waves.yaml"}) {
        const auto s = run_on_simulator(true, scenario, {{1, 1.0}, {41, 1.5}, {61, 1.0}}, 81);
        const auto r = analyze_hold_trial(s, 0.05, false);
        print(scenario.empty() ? "depth, still" : "depth, waves", r, 0.05, "m");
        expect_targets(r, true);
        // Up, buoyancy helps: the 6 s itself.
        EXPECT_LE(*r.phases[2].settle_s, 6.0);
    }
}

TEST(HoldTrialOnTheSimulator, HeadingStepsMeetTheTargetsInStillWaterAndInWaves) {
    for (const std::string scenario : {"", "config/scenarios/waves.yaml"}) {
        const auto s = run_on_simulator(false, scenario, {{1, 0}, {11, 90}, {26, 0}}, 41);
        const auto r = analyze_hold_trial(s, 2.0, true);
        print(scenario.empty() ? "heading, still" : "heading, waves", r, 2.0, "deg");
        expect_targets(r, false);
    }
}

}  // namespace
}  // namespace tritonz::cli
