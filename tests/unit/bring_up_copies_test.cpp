// Which datagrams go more than once while a participant comes up (bring_up_copies.hpp), on a fake clock.
#include <gtest/gtest.h>

#include "tritonz/common/bring_up_copies.hpp"

namespace tritonz {
namespace {

using namespace std::chrono_literals;

const Udp4Endpoint kNewTool{{192, 168, 2, 1}, 7412};
const Udp4Endpoint kTeleop{{192, 168, 2, 1}, 7410};
const std::array<std::uint8_t, 12> kPrefixA{1}, kPrefixB{2};

BringUpParams three() {
    BringUpParams p;
    p.copies = 3;
    p.window = 10s;
    p.budget_bytes = 10'000;
    p.max_datagram = 4'000;
    return p;
}

TEST(BringUpCopies, OffSendsOnce) {
    BringUpCopies c(BringUpParams{}, TimePoint{0});
    c.on_announcement(kPrefixA, {kNewTool}, TimePoint{0});
    EXPECT_EQ(c.copies_for(100, {kNewTool}, TimePoint{0}), 1);
}

TEST(BringUpCopies, ItsOwnFirstWindowWithinTheBudget) {
    BringUpCopies c(three(), TimePoint{0});
    EXPECT_EQ(c.copies_for(1'000, {kTeleop}, TimePoint{1s}), 3);
    EXPECT_EQ(c.copies_for(5'000, {kTeleop}, TimePoint{1s}), 1);  // larger than max_datagram: video
    EXPECT_EQ(c.copies_for(1'000, {kTeleop}, TimePoint{10s}), 1);  // the window is over
}

TEST(BringUpCopies, TheBudgetCapsWhatIsCopied) {
    BringUpCopies c(three(), TimePoint{0});
    // 2 extra copies of 2000 bytes: 4000 of 10000 each time.
    EXPECT_EQ(c.copies_for(2'000, {}, TimePoint{1s}), 3);
    EXPECT_EQ(c.copies_for(2'000, {}, TimePoint{1s}), 3);
    EXPECT_EQ(c.copies_for(2'000, {}, TimePoint{1s}), 1);  // 2000 left, 4000 wanted
    EXPECT_EQ(c.copies_for(500, {}, TimePoint{1s}), 3);    // 1000 of them
}

TEST(BringUpCopies, ARemoteParticipantFromItsFirstAnnouncementToItsLocatorsOnly) {
    BringUpCopies c(three(), TimePoint{0});
    const TimePoint later{60s};  // this participant's own window long over
    c.on_announcement(kPrefixA, {kNewTool}, later);
    EXPECT_EQ(c.copies_for(1'000, {kNewTool}, later + 1s), 3);
    EXPECT_EQ(c.copies_for(1'000, {kTeleop}, later + 1s), 1);  // another participant on the same host
    EXPECT_EQ(c.copies_for(1'000, {kTeleop, kNewTool}, later + 1s), 3);  // a datagram for both
    // Announcing again every 0.5 s does not extend its window.
    c.on_announcement(kPrefixA, {kNewTool}, later + 9s);
    EXPECT_EQ(c.copies_for(1'000, {kNewTool}, later + 10s), 1);
}

TEST(BringUpCopies, AFreshProcessOnTheSamePortIsANewBringUp) {
    BringUpCopies c(three(), TimePoint{0});
    c.on_announcement(kPrefixA, {kNewTool}, TimePoint{60s});
    EXPECT_EQ(c.copies_for(1'000, {kNewTool}, TimePoint{75s}), 1);
    // The tool exited; the next one gets the same port with a new GUID prefix.
    c.on_announcement(kPrefixB, {kNewTool}, TimePoint{76s});
    EXPECT_EQ(c.copies_for(1'000, {kNewTool}, TimePoint{77s}), 3);
}

TEST(BringUpCopies, FollowsABoundedNumberOfParticipants) {
    BringUpCopies c(three(), TimePoint{0});
    for (std::size_t i = 0; i < BringUpCopies::kMaxPeers + 10; ++i) {
        std::array<std::uint8_t, 12> prefix{};
        prefix[0] = static_cast<std::uint8_t>(i);
        prefix[1] = static_cast<std::uint8_t>(i >> 8);
        c.on_announcement(prefix, {{{10, 0, 0, 1}, static_cast<std::uint32_t>(7400 + i)}}, TimePoint{60s} + std::chrono::milliseconds(i));
    }
    // The newest is still followed; the oldest made room.
    EXPECT_EQ(c.copies_for(100, {{{10, 0, 0, 1}, static_cast<std::uint32_t>(7400 + BringUpCopies::kMaxPeers + 9)}}, TimePoint{61s}), 3);
    EXPECT_EQ(c.copies_for(100, {{{10, 0, 0, 1}, 7400}}, TimePoint{61s}), 1);
}

}  // namespace
}  // namespace tritonz
