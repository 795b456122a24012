#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tritonz/common/frame.hpp"

namespace tritonz {
namespace {

TEST(Frame, ShippedTritonzFrameGivesTheExpectedWrenchMatrix) {
    const Frame f = load_frame_file(std::string(TRITONZ_DEPLOY_DIR) + "/config/frame.yaml");
    ASSERT_EQ(f.thrusters.size(), 6u);
    const auto b = f.wrench_matrix();
    const int port = f.index_of("h_port");
    const int stbd = f.index_of("h_stbd");
    ASSERT_GE(port, 0);
    ASSERT_GE(stbd, 0);
    EXPECT_DOUBLE_EQ(b(0, port), 1.0);   // surge
    EXPECT_DOUBLE_EQ(b(3, port), 0.3);   // port thruster forward: yaw to starboard (+)
    EXPECT_DOUBLE_EQ(b(3, stbd), -0.3);
    // No thruster pushes sideways: sway is not producible by this frame.
    EXPECT_DOUBLE_EQ(b.row(1).cwiseAbs().sum(), 0.0);
    const int v = f.index_of("v_fwd_port");
    EXPECT_DOUBLE_EQ(b(2, v), 1.0);
    EXPECT_EQ(f.index_of("nope"), -1);
}

TEST(Frame, RejectsBadThrusters) {
    auto err = [](const std::string& yaml) {
        try {
            load_frame(ConfigSection::from_string(yaml, "f.yaml"));
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("<no error>");
    };
    EXPECT_THAT(err("thrusters: []\n"), ::testing::HasSubstr("must list at least one thruster"));
    EXPECT_THAT(err("thrusters:\n  - {name: a, position_m: [0,0,0], direction: [0,0,0]}\n"),
                ::testing::HasSubstr("thrusters[0].direction: must not be the zero vector"));
    EXPECT_THAT(err("thrusters:\n  - {name: a, position_m: [0,0,0], direction: [1,0,0]}\n"
                    "  - {name: a, position_m: [0,0,0], direction: [1,0,0]}\n"),
                ::testing::HasSubstr("listed twice"));
    EXPECT_THAT(err("thrusters:\n  - {name: a, position_m: [0,0], direction: [1,0,0]}\n"),
                ::testing::HasSubstr("position_m: must be a list of 3 numbers"));
}

TEST(Frame, DirectionIsNormalised) {
    const Frame f = load_frame(ConfigSection::from_string(
        "thrusters:\n  - {name: a, position_m: [0,0,0], direction: [1,1,0]}\n", "f.yaml"));
    EXPECT_NEAR(f.thrusters[0].direction.norm(), 1.0, 1e-12);
}

}  // namespace
}  // namespace tritonz
