#pragma once
// Publishes system/health for one service at a fixed period. The health writer's liveliness
// (deploy/profiles) lets readers see a dead process within about a second, even after kill -9.

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {

class HealthReporter {
public:
    HealthReporter(Participant& participant, std::string service, Duration period = std::chrono::seconds(1));
    ~HealthReporter();  // publishes HEALTH_STOPPING once, then stops
    HealthReporter(const HealthReporter&) = delete;
    HealthReporter& operator=(const HealthReporter&) = delete;

    // Published at once, not only at the next period, so a fault shows immediately.
    void set(msg::HealthState state, const std::string& detail);

private:
    void publish_locked();
    void run();

    Writer<msg::Health> writer_;
    msg::Health sample_;
    Duration period_;
    std::mutex mutex_;
    std::condition_variable cv_;
    bool stop_ = false;
    std::thread thread_;
};

}  // namespace tritonz
