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
#include <map>
#include <mutex>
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

int child_main(const char* service) {
    ShutdownSignal shutdown;
    Participant p(options());
    HealthReporter health(p, service);
    health.set(msg::HEALTH_OK, "waiting to be killed");
    shutdown.wait_for(60s);
    return 0;
}

pid_t spawn_child(const char* service) {
    char self[] = "/proc/self/exe";
    char flag[] = "--health-child";
    std::string name = service;
    char* argv[] = {self, flag, name.data(), nullptr};
    pid_t pid = 0;
    return posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv, environ) == 0 ? pid : -1;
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
        [&](const msg::Health& h) {
            if (h.service().to_string() == "doomed-child" && h.state() == msg::HEALTH_OK) {
                seen_ok = true;
            }
        },
        events);

    const pid_t pid = spawn_child("doomed-child");
    ASSERT_GT(pid, 0);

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

// With another process alive beside it, Fast DDS 2.9 can leave a killed writer's liveliness
// standing until its participant lease (3 s) ends; the per-instance deadline names the dead one.
TEST(HealthLiveliness, DeadlineNamesWhichOfTwoProcessesDied) {
    setenv("TRITONZ_VEHICLE", testing::unique_vehicle("deadline").c_str(), 1);
    Participant p(options());
    std::mutex m;
    std::map<std::string, EntityId> instances;
    std::vector<std::pair<EntityId, Clock::time_point>> missed;
    ReaderEvents events;
    events.on_deadline_missed = [&](const auto& instance) {
        std::lock_guard lock(m);
        missed.emplace_back(instance, Clock::now());
    };
    auto reader = p.make_reader(
        topics::system_health,
        [&](const msg::Health& h, const SampleMeta& meta) {
            std::lock_guard lock(m);
            instances[h.service().to_string()] = meta.instance;
        },
        events);
    const auto t_start = Clock::now();
    const pid_t doomed = spawn_child("doomed");
    const pid_t survivor = spawn_child("survivor");
    ASSERT_GT(doomed, 0);
    ASSERT_GT(survivor, 0);
    for (int i = 0; i < 300; ++i) {
        {
            std::lock_guard lock(m);
            if (instances.size() == 2) {
                break;
            }
        }
        std::this_thread::sleep_for(10ms);
    }
    std::this_thread::sleep_for(2s);  // both publishing at 1 Hz: no deadline missed
    {
        std::lock_guard lock(m);
        ASSERT_EQ(instances.size(), 2u);
        for (const auto& [instance, when] : missed) {
            std::printf("early miss: %s, %.3f s after start\n", instance == instances["doomed"] ? "doomed" : instance == instances["survivor"] ? "survivor" : "other",
                        std::chrono::duration<double>(when - t_start).count());
        }
        EXPECT_TRUE(missed.empty());
        missed.clear();
    }
    const auto killed_at = Clock::now();
    kill(doomed, SIGKILL);
    waitpid(doomed, nullptr, 0);
    std::this_thread::sleep_for(2500ms);
    kill(survivor, SIGTERM);
    waitpid(survivor, nullptr, 0);

    std::lock_guard lock(m);
    ASSERT_FALSE(missed.empty()) << "the dead process's deadline was never missed";
    EXPECT_EQ(missed.front().first, instances["doomed"]);
    const double after_s = std::chrono::duration<double>(missed.front().second - killed_at).count();
    std::printf("deadline missed for the killed process %.3f s after SIGKILL\n", after_s);
    EXPECT_LT(after_s, 1.8);  // 1.5 s deadline after its last 1 Hz sample, plus scheduling
    for (const auto& [instance, when] : missed) {
        EXPECT_NE(instance, instances["survivor"]) << "the live process was reported dead";
    }
}

}  // namespace
}  // namespace tritonz

int main(int argc, char** argv) {
    if (argc > 2 && std::strcmp(argv[1], "--health-child") == 0) {
        return tritonz::child_main(argv[2]);
    }
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
