#pragma once
// A service's side of systemd's notify protocol (Type=notify with WatchdogSec=, deploy/systemd):
// READY=1 once the process is in the data space with its hardware open, WATCHDOG=1 while its main
// loop beats, STOPPING=1 on the way out. Outside systemd (no NOTIFY_SOCKET) every call does nothing.

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/heartbeat.hpp"

namespace tritonz {

class SystemdNotifier {
public:
    explicit SystemdNotifier(const Heartbeat& heartbeat);
    ~SystemdNotifier();  // stops feeding, says STOPPING=1
    SystemdNotifier(const SystemdNotifier&) = delete;
    SystemdNotifier& operator=(const SystemdNotifier&) = delete;

    // READY=1 with a status line, and from now on the watchdog (when the unit asks for one).
    void ready(const std::string& status);
    // The watchdog interval systemd asked for; zero when it asked for none.
    Duration watchdog_interval() const { return interval_; }

private:
    void feed_loop();

    const Heartbeat& heartbeat_;
    Duration interval_{0};
    bool notified_ = false;  // systemd heard READY=1, so it is told STOPPING=1 too
    std::mutex mutex_;
    std::condition_variable wake_;
    bool stop_ = false;
    std::thread feeder_;  // only under systemd with a watchdog
};

}  // namespace tritonz
