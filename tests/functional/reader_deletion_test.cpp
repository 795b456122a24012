// Deleting a reader the moment its first sample arrives, as `tritonz status --once` and every
// wait-for-one-sample verb does. Fast DDS 2.9 announces a new match to the reader's listener in
// two calls, reading the listener afresh for each, and deleting the reader nulls it; the first
// sample can arrive on another thread between the two. Once in a CI run (under ASan) that was a
// SEGV in EDP::pairing_remote_writer_with_local_reader_after_security.
#include <gtest/gtest.h>

#include "../test_support.hpp"

#include <atomic>
#include <thread>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {
namespace {

using namespace std::chrono_literals;

TEST(ReaderDeletion, RightAfterTheFirstSampleFromAWriterStillBeingMatched) {
    DdsOptions o = DdsOptions::from_environment();
    o.vehicle = testing::unique_vehicle("reader_deletion");
    Participant a(o);
    Participant b(o);
    constexpr int kRounds = 600;
    for (int round = 0; round < kRounds; ++round) {
        std::atomic<bool> got{false};
        // The reader first: its side of the match then lands on a Fast DDS thread while the writer,
        // already matched on its side, is sending.
        auto reader = b.make_reader(topics::propulsion_thrusters, [&](const msg::ThrusterOutputs&) { got = true; });
        auto writer = a.make_writer(topics::propulsion_thrusters);
        const auto deadline = std::chrono::steady_clock::now() + 10s;
        msg::ThrusterOutputs sample;
        while (!got && std::chrono::steady_clock::now() < deadline) {
            writer.publish(sample);
            std::this_thread::yield();
        }
        ASSERT_TRUE(got) << "round " << round << ": nothing arrived in 10 s";
        reader.reset();
    }
}

}  // namespace
}  // namespace tritonz
