#include "tritonz/runtime/systemd_notifier.hpp"

#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

#include <cstdint>
#include <cstring>

namespace tritonz {

SystemdNotifier::SystemdNotifier(const Heartbeat& heartbeat) : heartbeat_(heartbeat) {
    std::uint64_t usec = 0;
    // unset_environment=0: a service's children (none today) would see the same socket.
    if (sd_watchdog_enabled(0, &usec) > 0) {
        interval_ = std::chrono::microseconds(usec);
    }
}

SystemdNotifier::~SystemdNotifier() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (feeder_.joinable()) {
        feeder_.join();
    }
    if (notified_) {
        sd_notify(0, "STOPPING=1");
    }
}

void SystemdNotifier::ready(const std::string& status) {
    const int r = sd_notifyf(0, "READY=1\nSTATUS=%s", status.c_str());
    if (r < 0) {
        spdlog::warn("cannot tell systemd this service is ready: {}", std::strerror(-r));
    }
    notified_ = r > 0;  // 0: not under systemd
    if (notified_ && interval_.count() > 0) {
        spdlog::info("systemd watchdog every {:.1f} s: fed while the main loop beats", to_seconds(interval_));
        feeder_ = std::thread([this] { feed_loop(); });
    }
}

void SystemdNotifier::feed_loop() {
    // Four chances per interval; the loop counts as stalled after half of one, so a stall is
    // reported well before systemd's own deadline and no single late ping costs a restart.
    const Duration period = interval_ / 4;
    const Duration max_silence = interval_ / 2;
    bool said_stalled = false;
    std::unique_lock lock(mutex_);
    while (!wake_.wait_for(lock, period, [this] { return stop_; })) {
        if (heartbeat_.fresh(max_silence)) {
            sd_notify(0, "WATCHDOG=1");
            if (said_stalled) {
                spdlog::info("main loop beating again");
                said_stalled = false;
            }
        } else if (!said_stalled) {
            spdlog::error("main loop silent for {:.2f} s: no longer feeding systemd's watchdog",
                          to_seconds(heartbeat_.silence()));
            sd_notifyf(0, "STATUS=main loop stalled");
            said_stalled = true;
        }
    }
}

}  // namespace tritonz
