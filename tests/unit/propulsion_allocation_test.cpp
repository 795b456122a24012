#include <gtest/gtest.h>

#include "tritonz/propulsion/pwm_mapping.hpp"
#include "tritonz/propulsion/thruster_allocator.hpp"

namespace tritonz::propulsion {
namespace {

Frame tritonz_frame() { return load_frame_file(std::string(TRITONZ_DEPLOY_DIR) + "/config/frame.yaml"); }

TEST(ThrusterAllocator, PureSurgeGivesEqualHorizontalAndZeroVertical) {
    const Frame f = tritonz_frame();
    const ThrusterAllocator a(f);
    const auto out = a.allocate({1, 0, 0, 0});
    EXPECT_FALSE(out.saturated);
    EXPECT_NEAR(out.efforts(f.index_of("h_port")), 1.0, 1e-9);
    EXPECT_NEAR(out.efforts(f.index_of("h_stbd")), 1.0, 1e-9);
    for (const char* v : {"v_fwd_port", "v_fwd_stbd", "v_aft_port", "v_aft_stbd"}) {
        EXPECT_NEAR(out.efforts(f.index_of(v)), 0.0, 1e-9) << v;
    }
    const auto half = a.allocate({0.5, 0, 0, 0});
    EXPECT_NEAR(half.efforts(f.index_of("h_port")), 0.5, 1e-9);
}

TEST(ThrusterAllocator, HeaveUsesAllFourVerticalsEqually) {
    const Frame f = tritonz_frame();
    const auto out = ThrusterAllocator(f).allocate({0, 0, -1, 0});  // up
    for (const char* v : {"v_fwd_port", "v_fwd_stbd", "v_aft_port", "v_aft_stbd"}) {
        EXPECT_NEAR(out.efforts(f.index_of(v)), -1.0, 1e-9) << v;
    }
    EXPECT_NEAR(out.efforts(f.index_of("h_port")), 0.0, 1e-9);
}

TEST(ThrusterAllocator, YawIsDifferentialThrust) {
    const Frame f = tritonz_frame();
    const auto out = ThrusterAllocator(f).allocate({0, 0, 0, 1});
    EXPECT_NEAR(out.efforts(f.index_of("h_port")), 1.0, 1e-9);
    EXPECT_NEAR(out.efforts(f.index_of("h_stbd")), -1.0, 1e-9);
}

TEST(ThrusterAllocator, SaturationKeepsTheCommandsDirection) {
    const Frame f = tritonz_frame();
    const ThrusterAllocator a(f);
    const auto out = a.allocate({1, 0, 0, 0.5});  // port would need 1.5
    EXPECT_TRUE(out.saturated);
    EXPECT_NEAR(out.efforts.cwiseAbs().maxCoeff(), 1.0, 1e-9);
    // The produced wrench is the command scaled down, not distorted: surge:yaw stays 2:1.
    const Eigen::Vector4d w = f.wrench_matrix() * out.efforts;
    const Eigen::Vector4d unsat = f.wrench_matrix() * (a.allocate({1, 0, 0, 0}).efforts * 1.0 + a.allocate({0, 0, 0, 0.5}).efforts);
    EXPECT_NEAR(w(0) / w(3), unsat(0) / unsat(3), 1e-9);
    EXPECT_GT(w(0), 0);
    EXPECT_GT(w(3), 0);
}

TEST(ThrusterAllocator, SwayIsUnachievableAndFlaggedNotFaked) {
    const Frame f = tritonz_frame();
    const ThrusterAllocator a(f);
    ASSERT_EQ(a.unachievable().size(), 1u);
    EXPECT_EQ(a.unachievable()[0], DofIndex::Sway);
    EXPECT_FALSE(a.achievable(DofIndex::Sway));
    EXPECT_TRUE(a.achievable(DofIndex::Surge));
    const auto out = a.allocate({0, 1, 0, 0});
    EXPECT_TRUE(out.unachievable_requested);
    EXPECT_NEAR(out.efforts.cwiseAbs().maxCoeff(), 0.0, 1e-12);  // no thruster spins for it
    EXPECT_FALSE(a.allocate({1, 0, 0, 0}).unachievable_requested);
}

TEST(ThrusterAllocator, AFrameWithSideThrustersCanSway) {
    const Frame f = load_frame(ConfigSection::from_string(
        "thrusters:\n"
        "  - {name: a, position_m: [0.2, 0, 0], direction: [0, 1, 0]}\n"
        "  - {name: b, position_m: [-0.2, 0, 0], direction: [0, 1, 0]}\n",
        "f.yaml"));
    const ThrusterAllocator a(f);
    EXPECT_TRUE(a.achievable(DofIndex::Sway));
    EXPECT_TRUE(a.achievable(DofIndex::Yaw));
    EXPECT_FALSE(a.achievable(DofIndex::Surge));
    EXPECT_FALSE(a.achievable(DofIndex::Heave));
}

TEST(PwmMapping, RangeNeutralReverseAndDeadBand) {
    PwmRange r;  // 1100-1500-1900, dead band 0.02
    EXPECT_EQ(effort_to_pwm(0.0, r, false), 1500);
    EXPECT_EQ(effort_to_pwm(1.0, r, false), 1900);
    EXPECT_EQ(effort_to_pwm(-1.0, r, false), 1100);
    EXPECT_EQ(effort_to_pwm(0.5, r, false), 1700);
    EXPECT_EQ(effort_to_pwm(0.5, r, true), 1300);
    EXPECT_EQ(effort_to_pwm(0.01, r, false), 1500);
    EXPECT_EQ(effort_to_pwm(2.0, r, false), 1900);
    EXPECT_EQ(effort_to_pwm(std::nan(""), r, false), 1500);
    PwmRange asym{1000, 1500, 2000, 0.0};
    EXPECT_EQ(effort_to_pwm(-0.5, asym, false), 1250);
}

}  // namespace
}  // namespace tritonz::propulsion
