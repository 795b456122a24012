#include <gtest/gtest.h>

#include <cmath>

#include "tritonz/sim/simulator.hpp"

namespace tritonz::sim {
namespace {

TEST(ThrusterModel, DeadBandAsymmetryAndLag) {
    ThrusterModel t({/*max_forward_n=*/1.0, /*max_reverse_n=*/0.5, /*dead_band=*/0.1, /*time_constant_s=*/0.2});
    EXPECT_DOUBLE_EQ(t.steady_thrust(0.05), 0.0);
    EXPECT_DOUBLE_EQ(t.steady_thrust(1.0), 1.0);
    EXPECT_DOUBLE_EQ(t.steady_thrust(-1.0), -0.5);
    EXPECT_DOUBLE_EQ(t.steady_thrust(std::nan("")), 0.0);
    // One time constant reaches 1 - 1/e of the target.
    for (int i = 0; i < 200; ++i) {
        t.step(1.0, 0.001);
    }
    EXPECT_NEAR(t.thrust(), 1.0 - std::exp(-1.0), 1e-9);
}

VehicleParams simple_params() {
    VehicleParams p;
    p.mass = Eigen::Vector3d(10, 20, 1).asDiagonal();
    p.drag_surge = Eigen::Matrix3d::Zero();
    p.drag_surge(0, 0) = 40;
    p.drag_sway = Eigen::Matrix3d::Zero();
    p.drag_sway(1, 1) = 40;
    p.drag_yaw = Eigen::Matrix3d::Zero();
    p.drag_yaw(2, 2) = 2;
    p.drag_linear = Eigen::Matrix3d::Zero();
    p.heave_mass_kg = 20;
    p.heave_drag_quadratic = 100;
    p.weight_n = 100;
    p.buoyancy_n = 100;
    return p;
}

TEST(VehicleModel, QuadraticDragSetsTerminalSpeed) {
    VehicleModel m(simple_params());
    for (int i = 0; i < 20000; ++i) {
        m.step(0.005, {1.0, 0, 0, 0}, {});
    }
    EXPECT_NEAR(m.state().u, std::sqrt(1.0 / 40.0), 1e-6);  // F = d u^2
    EXPECT_NEAR(m.state().east_m, 0.0, 1e-9);
}

TEST(VehicleModel, CurrentCarriesANeutralVehicle) {
    VehicleModel m(simple_params());
    Environment env;
    env.current_ned_mps = Eigen::Vector2d(0.0, 0.1);  // water flowing east
    for (int i = 0; i < 20000; ++i) {
        m.step(0.005, {}, env);
    }
    EXPECT_NEAR(m.state().v, 0.1, 1e-2);  // heading north, so east is starboard sway; quadratic drag converges slowly
    EXPECT_GT(m.state().east_m, 5.0);
}

TEST(VehicleModel, BuoyancyExcessRisesAndWeightExcessSinks) {
    auto p = simple_params();
    p.buoyancy_n = 101;
    VehicleModel up(p);
    VehicleState s;
    s.depth_m = 1.0;
    up.set_state(s);
    for (int i = 0; i < 400; ++i) {
        up.step(0.005, {}, {});
    }
    EXPECT_LT(up.state().depth_m, 1.0);
    p.buoyancy_n = 99;
    VehicleModel down(p);
    down.set_state(s);
    for (int i = 0; i < 400; ++i) {
        down.step(0.005, {}, {});
    }
    EXPECT_GT(down.state().depth_m, 1.0);
}

TEST(VehicleModel, TurningAtSpeedKeepsEnergyBounded) {
    // The Coriolis term must not create energy: coasting in a turn only slows down.
    VehicleModel m(simple_params());
    VehicleState s;
    s.u = 0.2;
    s.r = 0.3;
    m.set_state(s);
    const auto energy = [&] {
        const auto& x = m.state();
        return 0.5 * (10 * x.u * x.u + 20 * x.v * x.v + 1 * x.r * x.r);
    };
    double last = energy();
    for (int i = 0; i < 1000; ++i) {
        m.step(0.005, {}, {});
        const double e = energy();
        EXPECT_LE(e, last + 1e-12);
        last = e;
    }
}

TEST(Disturbances, WavesPushVerticallyAQuarterPeriodApartAndTurnTheFrame) {
    DisturbanceParams p;
    p.waves = true;
    p.wave_amplitude_n = 0.35;
    p.wave_heave_amplitude_n = 0.35;
    p.wave_yaw_amplitude_nm = 0.035;
    p.wave_period_s = 2.5;
    const auto start = environment_at(p, 0.0);  // the horizontal swing at 0, the vertical at its top
    EXPECT_NEAR(start.force_ned_n.norm(), 0.0, 1e-12);
    EXPECT_NEAR(start.heave_force_surface_n, -0.35, 1e-12);
    EXPECT_NEAR(start.yaw_moment_nm, 0.0, 1e-12);
    const auto quarter = environment_at(p, 2.5 / 4);
    EXPECT_NEAR(quarter.force_ned_n.norm(), 0.35, 1e-12);
    EXPECT_NEAR(quarter.heave_force_surface_n, 0.0, 1e-12);
    EXPECT_NEAR(quarter.yaw_moment_nm, 0.035, 1e-12);
    EXPECT_NEAR(quarter.wave_number_per_m, 0.644, 1e-3);  // a 9.8 m deep-water wave
}

TEST(Disturbances, WavesStartAtOnset) {
    DisturbanceParams p;
    p.waves = true;
    p.wave_onset_s = 10;
    p.wave_mean_force_n = 0.5;
    p.wave_amplitude_n = 0.0;
    p.wave_direction_rad = M_PI;  // travelling south
    EXPECT_DOUBLE_EQ(environment_at(p, 9.9).force_ned_n.norm(), 0.0);
    const auto f = environment_at(p, 10.0).force_ned_n;
    EXPECT_NEAR(f.x(), -0.5, 1e-12);
    EXPECT_NEAR(f.y(), 0.0, 1e-12);
}

TEST(SimConfig, BrokenScenarioFileIsAClearError) {
    const std::string deploy = TRITONZ_DEPLOY_DIR;
    try {
        load_sim_config(deploy + "/config/sim.yaml", "/nonexistent/waves.yaml");
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_STREQ(e.what(), "/nonexistent/waves.yaml: cannot open config file");
    }
}

}  // namespace
}  // namespace tritonz::sim
