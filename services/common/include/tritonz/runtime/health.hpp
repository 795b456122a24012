#pragma once
// Publishes system/health for one service at a fixed period. The health writer's liveliness
// (deploy/profiles) lets readers see a dead process within about a second, even after kill -9.
//
// It also watches system/health for its own service name from another process on the same
// vehicle: two propulsions (or two simulators) on one vehicle is never right. Of the two, the one
// that started later yields (on_duplicate with yields = true: the service stops with an error);
// the older one is told too (yields = false: it goes to its safe state and says so, loudly).

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {

struct DuplicateService {
    std::string service;
    std::string host;  // the other process
    std::uint32_t pid = 0;
    bool yields = false;  // true: this process is the newer one and must stop
    std::string describe() const;  // "another propulsion (pid 123 on rov) serves this vehicle"
};

// Which of two processes with one service name yields: the later start, then host, then pid, so
// both decide the same way without talking.
bool yields_to(const msg::Health& self, const msg::Health& other);

class HealthReporter {
public:
    using OnDuplicate = std::function<void(const DuplicateService&)>;

    HealthReporter(Participant& participant, std::string service, Duration period = std::chrono::seconds(1));
    ~HealthReporter();  // publishes HEALTH_STOPPING once, then stops
    HealthReporter(const HealthReporter&) = delete;
    HealthReporter& operator=(const HealthReporter&) = delete;

    // Published at once, not only at the next period, so a fault shows immediately.
    void set(msg::HealthState state, const std::string& detail);

    // Starts watching for another process under this service name. Call it where the node makes
    // its readers (last): `on_duplicate` runs on a DDS thread and may use all of the node.
    void watch_for_duplicates(Participant& participant, OnDuplicate on_duplicate);

    // The usual answer to a duplicate, for services with nothing to make safe first: log it (with
    // `harm`, what two of them would do, e.g. "two servo pulses on one gripper"); the newer one
    // sets its health to ERROR and yield_reason() from then on says why it must stop.
    void yield_to_older(Participant& participant, std::string harm);
    std::optional<std::string> yield_reason() const;

private:
    void publish_locked();
    void run();
    void on_peer(const msg::Health& h);

    OnDuplicate on_duplicate_;
    msg::Health identity_;  // service, pid, host, start: fixed at construction, read without mutex_
    msg::Health sample_;
    Duration period_;
    std::mutex mutex_;
    std::condition_variable cv_;
    bool stop_ = false;
    // The peer check must not take mutex_, which publish_locked holds: with intraprocess delivery
    // (a profile may turn it on) our own samples reach our reader inside publish.
    mutable std::mutex peers_mutex_;
    std::set<std::pair<std::string, std::uint32_t>> duplicates_told_;  // (host, pid) already reported
    std::optional<std::string> yield_reason_;                           // guarded by peers_mutex_
    Writer<msg::Health> writer_;
    std::thread thread_;
    Reader<msg::Health> peers_;  // last: its callback uses everything above
};

}  // namespace tritonz
