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

using Copied = std::vector<std::size_t>;

TEST(BringUpCopies, OffSendsOnce) {
    BringUpCopies c(BringUpParams{}, TimePoint{0});
    c.on_announcement(kPrefixA, {kNewTool}, TimePoint{0});
    EXPECT_EQ(c.copy_to(100, {kNewTool}, TimePoint{0}), Copied{});
}

TEST(BringUpCopies, ItsOwnFirstWindowWithinTheBudget) {
    BringUpCopies c(three(), TimePoint{0});
    EXPECT_EQ(c.copy_to(1'000, {kTeleop}, TimePoint{1s}), Copied{0});
    EXPECT_EQ(c.copy_to(5'000, {kTeleop}, TimePoint{1s}), Copied{});   // larger than max_datagram: video
    EXPECT_EQ(c.copy_to(1'000, {kTeleop}, TimePoint{10s}), Copied{});  // the window is over
}

TEST(BringUpCopies, TheBudgetCapsWhatIsCopiedToEachDestination) {
    BringUpCopies c(three(), TimePoint{0});
    // 2 extra copies of 2000 bytes to each destination: 8000 of 10000 for two.
    EXPECT_EQ(c.copy_to(2'000, {kTeleop, kNewTool}, TimePoint{1s}), (Copied{0, 1}));
    EXPECT_EQ(c.copy_to(2'000, {kTeleop}, TimePoint{1s}), Copied{});  // 2000 left, 4000 wanted
    EXPECT_EQ(c.copy_to(500, {kTeleop, kNewTool}, TimePoint{1s}), (Copied{0, 1}));  // 2000 of them
    EXPECT_EQ(c.stats().copied, 4u);
    EXPECT_EQ(c.stats().extra_bytes, 10'000u);
    EXPECT_EQ(c.stats().over_budget, 1u);
}

TEST(BringUpCopies, ARemoteParticipantFromItsFirstAnnouncementToItsLocatorsOnly) {
    BringUpCopies c(three(), TimePoint{0});
    const TimePoint later{60s};  // this participant's own window long over
    c.on_announcement(kPrefixA, {kNewTool}, later);
    EXPECT_EQ(c.copy_to(1'000, {kNewTool}, later + 1s), Copied{0});
    EXPECT_EQ(c.copy_to(1'000, {kTeleop}, later + 1s), Copied{});  // another participant on the same host
    EXPECT_EQ(c.copy_to(1'000, {kTeleop, kNewTool}, later + 1s), Copied{1});  // a datagram for both: the new one's copy
    // Announcing again every 0.5 s does not extend its window.
    c.on_announcement(kPrefixA, {kNewTool}, later + 9s);
    EXPECT_EQ(c.copy_to(1'000, {kNewTool}, later + 10s), Copied{});
}

TEST(BringUpCopies, ARemoteBringUpPaysFromItsOwnBudget) {
    BringUpCopies c(three(), TimePoint{0});
    c.on_announcement(kPrefixA, {kNewTool}, TimePoint{1s});
    // Both in their windows: the new tool's copies come from its budget, teleop's from ours.
    EXPECT_EQ(c.copy_to(2'000, {kNewTool, kTeleop}, TimePoint{2s}), (Copied{0, 1}));
    EXPECT_EQ(c.copy_to(2'000, {kNewTool, kTeleop}, TimePoint{2s}), (Copied{0, 1}));
    // Ours is spent (8000 of 10000); the new tool's (8000) too: then ours pays no more either.
    EXPECT_EQ(c.copy_to(2'000, {kNewTool, kTeleop}, TimePoint{2s}), Copied{});
}

TEST(BringUpCopies, AFreshProcessOnTheSamePortIsANewBringUp) {
    BringUpCopies c(three(), TimePoint{0});
    c.on_announcement(kPrefixA, {kNewTool}, TimePoint{60s});
    EXPECT_EQ(c.copy_to(1'000, {kNewTool}, TimePoint{75s}), Copied{});
    // The tool exited; the next one gets the same port with a new GUID prefix.
    c.on_announcement(kPrefixB, {kNewTool}, TimePoint{76s});
    EXPECT_EQ(c.copy_to(1'000, {kNewTool}, TimePoint{77s}), Copied{0});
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
    EXPECT_EQ(c.copy_to(100, {{{10, 0, 0, 1}, static_cast<std::uint32_t>(7400 + BringUpCopies::kMaxPeers + 9)}}, TimePoint{61s}), Copied{0});
    EXPECT_EQ(c.copy_to(100, {{{10, 0, 0, 1}, 7400}}, TimePoint{61s}), Copied{});
}

// A participant with two addresses gets every datagram at both: its copies go to one, the
// address it was heard from, else the first it announced.
TEST(BringUpCopies, ATwoAddressParticipantGetsItsCopiesAtTheAddressItWasHeardFrom) {
    BringUpCopies c(three(), TimePoint{0});
    const Udp4Endpoint first{{192, 168, 2, 1}, 7412}, second{{192, 168, 3, 1}, 7412};
    c.on_announcement(kPrefixA, {first, second}, TimePoint{60s}, second.address);
    EXPECT_EQ(c.copy_to(1'000, {first, second, kTeleop}, TimePoint{61s}), Copied{1});
    EXPECT_EQ(c.copy_to(1'000, {second, first}, TimePoint{61s}), Copied{0});
    EXPECT_EQ(c.stats().extra_bytes, 4'000u);  // 2 copies of 2 datagrams, not of 4
    // Heard from neither of them (a relay): the first destination gets them.
    c.on_announcement(kPrefixB, {kTeleop, {{10, 0, 0, 9}, 7410}}, TimePoint{60s}, {10, 0, 0, 7});
    EXPECT_EQ(c.copy_to(1'000, {{{10, 0, 0, 9}, 7410}, kTeleop}, TimePoint{61s}), Copied{0});
}

// A handshake message names the participant it is for; the transport sends it only where that
// participant listens (and wherever nobody announced: a multicast group, a peer not heard yet).
TEST(BringUpCopies, AParticipantIsReachedAtTheLocatorsItAnnounced) {
    BringUpCopies c(BringUpParams{}, TimePoint{0});  // copies off: announcements are still learnt
    const Udp4Endpoint multicast{{239, 255, 0, 1}, 7400};
    const Udp4Endpoint second_address{{192, 168, 3, 1}, 7412};
    c.on_announcement(kPrefixA, {kNewTool, second_address}, TimePoint{0});
    c.on_announcement(kPrefixB, {kTeleop}, TimePoint{0});
    EXPECT_EQ(c.reaching(kPrefixA, {kTeleop, kNewTool, multicast, second_address}), (Copied{1, 2, 3}));
    EXPECT_EQ(c.reaching(kPrefixB, {kTeleop, kNewTool}), Copied{0});
    EXPECT_EQ(c.reaching(kPrefixB, {kNewTool}), Copied{});  // sent there, B would not get it
    const std::array<std::uint8_t, 12> unheard{3};
    EXPECT_EQ(c.reaching(unheard, {kTeleop, kNewTool}), (Copied{0, 1}));
}

}  // namespace
}  // namespace tritonz
