#include <gtest/gtest.h>

#include "tritonz/common/surge_trial.hpp"

namespace tritonz {
namespace {

TEST(SurgeTrial, InterpolatesTheCrossingAndFindsTopSpeed) {
    // 0.1 m/s after a 2 s ramp; sampled every second.
    std::vector<TrialSample> s;
    double d = 0;
    for (int t = 0; t <= 50; ++t) {
        const double v = t < 2 ? 0.05 * t : 0.1;
        s.push_back({100.0 + t, d, v});
        d += v;
    }
    const auto r = analyze_surge_trial(s, 4.0);
    ASSERT_TRUE(r.completed);
    EXPECT_NEAR(r.time_s, 41.5, 1e-9);  // d(t) = 0.05 + 0.1 (t - 2) from t = 2
    EXPECT_DOUBLE_EQ(r.top_speed_mps, 0.1);
    EXPECT_DOUBLE_EQ(r.time_to_top_speed_s, 2.0);
    EXPECT_NEAR(r.average_speed_mps, 4.0 / r.time_s, 1e-12);
}

TEST(SurgeTrial, IncompleteRunReportsDistanceCovered) {
    const std::vector<TrialSample> s{{0, 0, 0}, {1, 0.5, 0.5}, {2, 1.0, 0.5}};
    const auto r = analyze_surge_trial(s, 4.0);
    EXPECT_FALSE(r.completed);
    EXPECT_DOUBLE_EQ(r.time_s, 2.0);
    EXPECT_DOUBLE_EQ(r.average_speed_mps, 0.5);
}

TEST(SurgeTrial, EmptySeries) {
    EXPECT_FALSE(analyze_surge_trial({}, 4.0).completed);
}

}  // namespace
}  // namespace tritonz
