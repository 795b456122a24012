#include <gtest/gtest.h>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/clock_offset.hpp"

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

namespace tritonz {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kHour = 3600'000 * kMs;

TEST(ClockOffsetEstimator, FindsAPeerAnHourAheadOrBehindToWithinTheFastestDelay) {
    for (const std::int64_t peer_offset : {kHour, -kHour, std::int64_t{0}}) {
        ClockOffsetEstimator e;
        EXPECT_FALSE(e.offset_ns());
        // Delays of 3 to 40 ms; the peer stamps with its own clock.
        const std::int64_t delays[] = {12, 40, 3, 25, 8};
        for (int i = 0; i < 50; ++i) {
            const std::int64_t sent_here = 1'700'000'000'000 * kMs + i * 50 * kMs;
            e.add(sent_here + peer_offset, sent_here + delays[i % 5] * kMs, TimePoint{i * 50ms});
        }
        EXPECT_EQ(*e.offset_ns(), peer_offset - 3 * kMs);
        // A sample that took 40 ms is 37 ms slower than the fastest, whatever the offset.
        const std::int64_t t = 1'800'000'000'000 * kMs;
        EXPECT_EQ(*e.excess_delay_ns(t + peer_offset, t + 40 * kMs), 37 * kMs);
        EXPECT_EQ(*e.excess_delay_ns(t + peer_offset, t + 1 * kMs), 0);  // faster than the floor: 0, never negative
    }
}

TEST(ClockOffsetEstimator, FollowsAPeerClockStepWithinTwoWindows) {
    ClockOffsetEstimator e(1s);
    const std::int64_t base = 1'700'000'000'000 * kMs;
    TimePoint now{0};
    for (int i = 0; i < 20; ++i, now += 100ms) e.add(base + i * 100 * kMs, base + i * 100 * kMs + 5 * kMs, now);
    EXPECT_EQ(*e.offset_ns(), -5 * kMs);
    // The peer's clock steps back a day: its stamps now look a day old. The old floor (5 ms)
    // makes them look late until it ages out.
    const std::int64_t day = 24 * kHour;
    for (int i = 20; i < 45; ++i, now += 100ms) e.add(base + i * 100 * kMs - day, base + i * 100 * kMs + 5 * kMs, now);
    EXPECT_EQ(*e.offset_ns(), -day - 5 * kMs);
}

TEST(ClockOffsetEstimator, ForgetsEverythingAfterTwoSilentWindows) {
    ClockOffsetEstimator e(1s);
    e.add(0, 100 * kMs, TimePoint{0});
    e.add(0, 150 * kMs, TimePoint{1500ms});  // one window on: the 100 ms floor still counts
    EXPECT_EQ(*e.offset_ns(), -100 * kMs);
    e.add(0, 200 * kMs, TimePoint{4s});  // two silent windows: a fresh start
    EXPECT_EQ(*e.offset_ns(), -200 * kMs);
}

}  // namespace
}  // namespace tritonz

#include "tritonz/common/link_quality.hpp"

namespace tritonz {
namespace {

using namespace std::chrono_literals;

TEST(LinkQuality, LossFromSequenceGapsAgeAndLinkLost) {
    LinkQuality q;
    EXPECT_FALSE(q.loss_pct(TimePoint{0}));
    EXPECT_FALSE(q.lost(TimePoint{10s}));  // never heard: unknown, not lost
    const std::int64_t base = 1'700'000'000LL * 1'000'000'000LL;
    TimePoint now{0};
    // 50 Hz for 4 s, every fifth sample lost.
    for (std::uint32_t seq = 1; seq <= 200; ++seq, now += 20ms) {
        if (seq % 5 != 0) q.on_sample(seq, base + now.count() + 3'600'000'000'000LL, base + now.count() + 2'000'000, now);
    }
    EXPECT_NEAR(*q.loss_pct(now), 20.0, 0.6);
    EXPECT_EQ(*q.clock_offset_ns(), 3'600'000'000'000LL - 2'000'000);  // the vehicle an hour ahead
    EXPECT_TRUE(q.offset_warning());
    EXPECT_EQ(*q.since_last(now), 40ms);  // seq 199 came at 3.96 s, 200 was lost
    EXPECT_FALSE(q.lost(now + 1s));
    EXPECT_TRUE(q.lost(now + 2s));
    EXPECT_EQ(*q.loss_pct(now + 2s), 100.0);
}

TEST(LinkQuality, ARestartedWriterIsNoLoss) {
    LinkQuality q;
    q.on_sample(500, 0, 0, TimePoint{0});
    q.on_sample(501, 0, 0, TimePoint{20ms});
    q.on_sample(1, 0, 0, TimePoint{40ms});
    q.on_sample(2, 0, 0, TimePoint{60ms});
    EXPECT_EQ(*q.loss_pct(TimePoint{60ms}), 0.0);
    EXPECT_FALSE(q.offset_warning());
}

}  // namespace
}  // namespace tritonz
