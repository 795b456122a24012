#include <gtest/gtest.h>

#include "tritonz/common/clock.hpp"

namespace tritonz {
namespace {

using namespace std::chrono_literals;

TEST(FakeClock, MovesOnlyWhenTold) {
    FakeClock clock(TimePoint{5s});
    EXPECT_EQ(clock.now(), TimePoint{5s});
    clock.advance(250ms);
    EXPECT_EQ(clock.now(), TimePoint{5250ms});
    clock.sleep_until(TimePoint{6s});
    EXPECT_EQ(clock.now(), TimePoint{6s});
    clock.sleep_until(TimePoint{1s});  // the past: time never goes back
    EXPECT_EQ(clock.now(), TimePoint{6s});
}

TEST(SteadyClock, IsMonotonicAndSleeps) {
    SteadyClock clock;
    const auto a = clock.now();
    clock.sleep_until(a + 2ms);
    const auto b = clock.now();
    EXPECT_GE(b - a, 2ms);
}

TEST(Clock, SecondsConversionsRoundTrip) {
    EXPECT_DOUBLE_EQ(to_seconds(1500ms), 1.5);
    EXPECT_EQ(from_seconds(0.25), Duration{250ms});
    EXPECT_GT(realtime_ns(), 1'600'000'000ULL * 1'000'000'000ULL);  // after 2020
}

}  // namespace
}  // namespace tritonz

namespace tritonz {
namespace {

using namespace std::chrono_literals;

TEST(Ticker, TicksAreAbsoluteAndAStallStartsAfresh) {
    FakeClock clock(TimePoint{0ms});
    Ticker ticker(clock, 20ms);
    clock.advance(5ms);  // the loop's own work does not shift the grid
    ticker.wait_next();
    EXPECT_EQ(clock.now(), TimePoint{20ms});
    ticker.wait_next();
    EXPECT_EQ(clock.now(), TimePoint{40ms});
    clock.advance(1s);  // a stall far past ten periods
    ticker.wait_next();
    EXPECT_EQ(clock.now(), TimePoint{1040ms});  // no burst of catch-up ticks
    ticker.wait_next();
    EXPECT_EQ(clock.now(), TimePoint{1060ms});
}

}  // namespace
}  // namespace tritonz
