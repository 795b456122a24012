// The ready and watchdog path of every service, against a notify socket this test listens on (as
// systemd does for Type=notify units), with the main loop's heartbeat on a fake clock.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/heartbeat.hpp"
#include "tritonz/runtime/systemd_notifier.hpp"

namespace tritonz {
namespace {

using namespace std::chrono_literals;

class NotifySocket {
public:
    NotifySocket() {
        path_ = (std::filesystem::temp_directory_path() / ("tritonz-notify-" + std::to_string(getpid()))).string();
        std::filesystem::remove(path_);
        fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
        sockaddr_un addr{};
        addr.sun_family = AF_UNIX;
        path_.copy(addr.sun_path, sizeof(addr.sun_path) - 1);
        EXPECT_EQ(bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
        timeval tv{0, 50'000};
        setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    }
    ~NotifySocket() {
        close(fd_);
        std::filesystem::remove(path_);
    }
    const std::string& path() const { return path_; }
    // Every message that arrives within `window`.
    std::vector<std::string> receive_for(std::chrono::milliseconds window) {
        std::vector<std::string> got;
        const auto end = std::chrono::steady_clock::now() + window;
        char buf[512];
        while (std::chrono::steady_clock::now() < end) {
            const ssize_t n = recv(fd_, buf, sizeof(buf), 0);
            if (n > 0) got.emplace_back(buf, static_cast<std::size_t>(n));
        }
        return got;
    }

private:
    std::string path_;
    int fd_ = -1;
};

int count(const std::vector<std::string>& v, const std::string& what) {
    int n = 0;
    for (const auto& m : v) n += m.find(what) != std::string::npos ? 1 : 0;
    return n;
}

class SystemdNotify : public ::testing::Test {
protected:
    void SetUp() override {
        setenv("NOTIFY_SOCKET", socket_.path().c_str(), 1);
        setenv("WATCHDOG_USEC", "200000", 1);  // 200 ms: fed every 50 ms, stalled after 100 ms
        setenv("WATCHDOG_PID", std::to_string(getpid()).c_str(), 1);
    }
    void TearDown() override {
        unsetenv("NOTIFY_SOCKET");
        unsetenv("WATCHDOG_USEC");
        unsetenv("WATCHDOG_PID");
    }
    NotifySocket socket_;
    FakeClock clock_{TimePoint{std::chrono::seconds(100)}};
    Heartbeat heartbeat_{clock_};
};

TEST_F(SystemdNotify, ReadyFirstThenWatchdogWhileTheLoopBeats) {
    SystemdNotifier notifier(heartbeat_);
    EXPECT_EQ(notifier.watchdog_interval(), 200ms);
    notifier.ready("tritonz-test up");
    const auto got = socket_.receive_for(400ms);
    ASSERT_FALSE(got.empty());
    EXPECT_NE(got.front().find("READY=1"), std::string::npos) << got.front();
    EXPECT_NE(got.front().find("STATUS=tritonz-test up"), std::string::npos) << got.front();
    // 400 ms at a ping per 50 ms: about 8 (scheduling may cost one or two).
    EXPECT_GE(count(got, "WATCHDOG=1"), 5);
    EXPECT_EQ(count(got, "READY=1"), 1);
}

TEST_F(SystemdNotify, AStalledLoopIsNoLongerVouchedFor) {
    SystemdNotifier notifier(heartbeat_);
    notifier.ready("up");
    socket_.receive_for(150ms);
    clock_.advance(150ms);  // no beat for longer than half the interval
    // A ping sent just before the advance may still be in the socket: the first 60 ms are not
    // counted for pings (the feeder looks every 50 ms), only for the stall status.
    const auto first = socket_.receive_for(60ms);
    auto got = socket_.receive_for(300ms);
    EXPECT_EQ(count(got, "WATCHDOG=1"), 0);
    EXPECT_EQ(count(first, "STATUS=main loop stalled") + count(got, "STATUS=main loop stalled"), 1);
    heartbeat_.beat();  // the loop turns again
    got = socket_.receive_for(200ms);
    EXPECT_GE(count(got, "WATCHDOG=1"), 2);
}

TEST_F(SystemdNotify, StoppingOnTheWayOut) {
    {
        SystemdNotifier notifier(heartbeat_);
        notifier.ready("up");
    }
    const auto got = socket_.receive_for(100ms);
    ASSERT_FALSE(got.empty());
    EXPECT_NE(got.back().find("STOPPING=1"), std::string::npos) << got.back();
}

TEST(SystemdNotifyAbsent, OutsideSystemdNothingIsSentAndNothingFails) {
    unsetenv("NOTIFY_SOCKET");
    unsetenv("WATCHDOG_USEC");
    FakeClock clock;
    Heartbeat heartbeat(clock);
    SystemdNotifier notifier(heartbeat);
    EXPECT_EQ(notifier.watchdog_interval(), Duration{0});
    notifier.ready("up");  // no socket: a no-op
}

TEST(HeartbeatClock, SilenceIsTimeSinceTheLastBeat) {
    FakeClock clock;
    Heartbeat heartbeat(clock);
    clock.advance(300ms);
    EXPECT_EQ(heartbeat.silence(), 300ms);
    EXPECT_FALSE(heartbeat.fresh(200ms));
    heartbeat.beat();
    clock.advance(50ms);
    EXPECT_TRUE(heartbeat.fresh(200ms));
}

}  // namespace
}  // namespace tritonz
