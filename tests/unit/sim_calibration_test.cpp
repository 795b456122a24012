// The simulator against the paper's pool trials (Table II): full surge over 400 cm.
#include <gtest/gtest.h>

#include <cmath>

#include "tritonz/common/surge_trial.hpp"
#include "tritonz/sim/simulator.hpp"

namespace tritonz::sim {
namespace {

std::string deploy(const std::string& rel) { return std::string(TRITONZ_DEPLOY_DIR) + "/" + rel; }

TrialResult run_full_surge(const std::string& scenario) {
    Simulator sim(load_sim_config(deploy("config/sim.yaml"), scenario.empty() ? "" : deploy(scenario)));
    const int port = sim.config().frame.index_of("h_port");
    const int stbd = sim.config().frame.index_of("h_stbd");
    std::vector<double> efforts(sim.config().frame.thrusters.size(), 0.0);
    efforts[static_cast<std::size_t>(port)] = 1.0;
    efforts[static_cast<std::size_t>(stbd)] = 1.0;
    sim.set_efforts(efforts);

    std::vector<TrialSample> samples;
    const auto start = sim.state();
    while (sim.time_s() < 90.0) {
        sim.run_for(0.02);
        const auto& s = sim.state();
        const double d = std::hypot(s.north_m - start.north_m, s.east_m - start.east_m);
        samples.push_back({sim.time_s(), d, std::hypot(s.u, s.v)});
        if (d >= 4.2) {
            break;
        }
    }
    const auto r = analyze_surge_trial(samples, 4.0);
    std::printf("%s: 400 cm in %.2f s, average %.2f cm/s, top %.2f cm/s after %.2f s\n",
                scenario.empty() ? "still water" : scenario.c_str(), r.time_s, r.average_speed_mps * 100,
                r.top_speed_mps * 100, r.time_to_top_speed_s);
    return r;
}

TEST(SimCalibration, StillWaterTrialMatchesThePaper) {
    const auto r = run_full_surge("");
    ASSERT_TRUE(r.completed);
    // DESIGN.md section 5: 400 cm in 30-33 s, top speed 13-14.5 cm/s reached within 6 s.
    EXPECT_GE(r.time_s, 30.0);
    EXPECT_LE(r.time_s, 33.0);
    EXPECT_GE(r.top_speed_mps, 0.130);
    EXPECT_LE(r.top_speed_mps, 0.145);
    EXPECT_LE(r.time_to_top_speed_s, 6.0);
    EXPECT_GT(r.time_to_top_speed_s, 1.0);  // an 11 kg vehicle does not jump to speed
}

TEST(SimCalibration, WavesSlowTheRunLikeTrialFour) {
    const auto still = run_full_surge("");
    const auto waves = run_full_surge("config/scenarios/waves.yaml");
    ASSERT_TRUE(waves.completed);
    // Paper trial 4: 39 s instead of about 31 s.
    EXPECT_GE(waves.time_s, 36.0);
    EXPECT_LE(waves.time_s, 42.0);
    EXPECT_GT(waves.time_s, still.time_s + 4.0);
    EXPECT_LT(waves.average_speed_mps, still.average_speed_mps);
}

TEST(SimCalibration, NeutralVehicleFloatsUpAndStaysAtTheSurface) {
    Simulator sim(load_sim_config(deploy("config/sim.yaml")));
    ASSERT_GT(sim.state().depth_m, 0.0);
    sim.run_for(60.0);
    EXPECT_DOUBLE_EQ(sim.state().depth_m, 0.0);
    EXPECT_NEAR(sim.state().north_m, 0.0, 1e-9);
}

TEST(SimCalibration, VerticalThrustersDive) {
    Simulator sim(load_sim_config(deploy("config/sim.yaml")));
    std::vector<double> efforts(6, 0.0);
    for (const char* name : {"v_fwd_port", "v_fwd_stbd", "v_aft_port", "v_aft_stbd"}) {
        efforts[static_cast<std::size_t>(sim.config().frame.index_of(name))] = 1.0;
    }
    sim.set_efforts(efforts);
    const double before = sim.state().depth_m;
    sim.run_for(10.0);
    EXPECT_GT(sim.state().depth_m, before + 0.2);
    EXPECT_GT(sim.state().w, 0.0);
}

TEST(SimCalibration, DifferentialThrustYawsClockwise) {
    Simulator sim(load_sim_config(deploy("config/sim.yaml")));
    std::vector<double> efforts(6, 0.0);
    efforts[static_cast<std::size_t>(sim.config().frame.index_of("h_port"))] = 1.0;
    efforts[static_cast<std::size_t>(sim.config().frame.index_of("h_stbd"))] = -1.0;
    sim.set_efforts(efforts);
    sim.run_for(3.0);
    EXPECT_GT(sim.state().r, 0.05);  // port pushing forward turns the bow to starboard
    EXPECT_GT(sim.state().heading_rad, 0.1);
}

TEST(SimCalibration, InvalidEffortsAreTreatedAsNeutral) {
    Simulator sim(load_sim_config(deploy("config/sim.yaml")));
    sim.set_efforts({std::nan(""), 5.0, -INFINITY, 0, 0, 0});
    sim.run_for(5.0);
    EXPECT_NEAR(sim.state().u, 0.0, 1e-12);
    EXPECT_NEAR(sim.state().r, 0.0, 1e-12);
}

}  // namespace
}  // namespace tritonz::sim
