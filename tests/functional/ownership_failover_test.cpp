// pilot/command ownership: the strongest live source drives; when it goes silent the next one
// takes over; when it comes back it takes control again.
#include <gtest/gtest.h>

#include "../test_support.hpp"

#include <atomic>
#include <thread>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {
namespace {

using namespace std::chrono_literals;

struct PilotWriter {
    Writer<msg::PilotCommand> writer;
    msg::PilotCommand cmd;
    std::atomic<bool> sending{true};
    std::atomic<bool> stop{false};
    std::thread thread;

    PilotWriter(Participant& p, msg::PilotSource source, std::uint32_t strength) {
        WriterOptions o;
        o.ownership_strength = strength;
        writer = p.make_writer(topics::pilot_command, o);
        cmd.source(source);
        cmd.gain(1.0f);
        thread = std::thread([this] {
            while (!stop) {
                if (sending) {
                    writer.publish(cmd);
                }
                std::this_thread::sleep_for(50ms);  // 20 Hz, as teleop
            }
        });
    }
    ~PilotWriter() {
        stop = true;
        thread.join();
    }
};

TEST(OwnershipFailover, StrongestLivePilotDrivesAndTheNextTakesOver) {
    DdsOptions o = DdsOptions::from_environment();
    o.vehicle = testing::unique_vehicle("ownership");
    Participant vehicle(o);
    Participant topside_host(o);
    Participant handheld_host(o);

    std::atomic<int> from_topside{0};
    std::atomic<int> from_handheld{0};
    auto reader = vehicle.make_reader(topics::pilot_command, [&](const msg::PilotCommand& c) {
        (c.source() == msg::PILOT_SOURCE_TOPSIDE ? from_topside : from_handheld)++;
    });
    PilotWriter handheld(handheld_host, msg::PILOT_SOURCE_HANDHELD, 10);
    PilotWriter topside(topside_host, msg::PILOT_SOURCE_TOPSIDE, 40);

    auto wait_for = [](const std::atomic<int>& counter, int at_least, Duration timeout) {
        const auto end = std::chrono::steady_clock::now() + timeout;
        while (counter < at_least && std::chrono::steady_clock::now() < end) {
            std::this_thread::sleep_for(10ms);
        }
        return counter >= at_least;
    };
    ASSERT_TRUE(wait_for(from_topside, 10, 5s));
    // With both live, only the topside gets through.
    from_handheld = 0;
    std::this_thread::sleep_for(600ms);
    EXPECT_EQ(from_handheld, 0);

    // Topside goes silent (process alive, no commands): the handheld takes over after the deadline.
    topside.sending = false;
    const auto silent_at = std::chrono::steady_clock::now();
    ASSERT_TRUE(wait_for(from_handheld, 1, 3s)) << "the handheld never took over";
    const double takeover_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - silent_at).count();
    std::printf("handheld took over %.3f s after the topside went silent\n", takeover_s);
    EXPECT_LT(takeover_s, 1.5);

    // Topside back: it owns the topic again and the handheld is shut out.
    topside.sending = true;
    from_topside = 0;
    ASSERT_TRUE(wait_for(from_topside, 5, 3s));
    std::this_thread::sleep_for(200ms);
    from_handheld = 0;
    std::this_thread::sleep_for(500ms);
    EXPECT_EQ(from_handheld, 0);
}

}  // namespace
}  // namespace tritonz
