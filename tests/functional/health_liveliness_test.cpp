// A process that dies without a word (kill -9) is seen as gone by system/health readers within
// about a second, through the health writer's liveliness lease.
#include <gtest/gtest.h>

#include "../test_support.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include "tritonz/common/shutdown.hpp"
#include "tritonz/runtime/health.hpp"

extern char** environ;

namespace tritonz {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// The child reads the vehicle from TRITONZ_VEHICLE, which the parent sets before spawning it.
DdsOptions options() { return DdsOptions::from_environment(); }

int child_main() {
    ShutdownSignal shutdown;
    Participant p(options());
    HealthReporter health(p, "doomed-child");
    health.set(msg::HEALTH_OK, "waiting to be killed");
    shutdown.wait_for(60s);
    return 0;
}

TEST(HealthLiveliness, KilledProcessIsSeenDeadWithinAboutASecond) {
    std::atomic<bool> seen_ok{false};
    std::atomic<int> alive{0};
    std::atomic<int> not_alive{0};
    std::atomic<Clock::rep> lost_at{0};

    setenv("TRITONZ_VEHICLE", testing::unique_vehicle("liveliness").c_str(), 1);
    Participant p(options());
    ReaderEvents events;
    events.on_liveliness_changed = [&](int a, int na, const auto&) {
        alive = a;
        if (na > not_alive) {
            lost_at = Clock::now().time_since_epoch().count();
        }
        not_alive = na;
    };
    auto reader = p.make_reader(
        topics::system_health,
        [&](const msg::Health& h, const auto&) {
            if (h.service().to_string() == "doomed-child" && h.state() == msg::HEALTH_OK) {
                seen_ok = true;
            }
        },
        events);

    char self[] = "/proc/self/exe";
    char flag[] = "--health-child";
    char* argv[] = {self, flag, nullptr};
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv, environ), 0);

    for (int i = 0; i < 200 && !(seen_ok && alive == 1); ++i) {
        std::this_thread::sleep_for(25ms);
    }
    ASSERT_TRUE(seen_ok) << "the child's health never arrived";
    ASSERT_EQ(alive, 1);
    std::this_thread::sleep_for(1500ms);  // a live writer keeps its lease
    EXPECT_EQ(not_alive, 0);

    const auto killed_at = Clock::now();
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    waitpid(pid, nullptr, 0);
    for (int i = 0; i < 200 && not_alive == 0; ++i) {
        std::this_thread::sleep_for(10ms);
    }
    ASSERT_EQ(not_alive, 1) << "liveliness was never lost";
    EXPECT_EQ(alive, 0);
    const double after_s =
        std::chrono::duration<double>(Clock::time_point(Clock::duration(lost_at.load())) - killed_at).count();
    std::printf("liveliness lost %.3f s after SIGKILL\n", after_s);
    EXPECT_LT(after_s, 1.6);  // 1 s lease, plus the announcement period and scheduling
}

}  // namespace
}  // namespace tritonz

int main(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "--health-child") == 0) {
        return tritonz::child_main();
    }
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
