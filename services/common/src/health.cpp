#include "tritonz/runtime/health.hpp"

#include <unistd.h>

#include "tritonz/common/process_stats.hpp"

namespace tritonz {

HealthReporter::HealthReporter(Participant& participant, std::string service, Duration period)
    : writer_(participant.make_writer(topics::system_health)), period_(period) {
    sample_.service(service);  // the IDL bound (fixed_string) truncates
    sample_.state(msg::HEALTH_STARTING);
    sample_.pid(static_cast<std::uint32_t>(getpid()));
    char host[64] = {};
    gethostname(host, sizeof(host) - 1);
    sample_.host(host);
    {
        std::lock_guard lock(mutex_);
        publish_locked();
    }
    thread_ = std::thread([this] { run(); });
}

HealthReporter::~HealthReporter() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
        sample_.state(msg::HEALTH_STOPPING);
        sample_.detail("shutting down");
        publish_locked();
    }
    cv_.notify_all();
    thread_.join();
}

void HealthReporter::set(msg::HealthState state, const std::string& detail) {
    std::lock_guard lock(mutex_);
    auto bounded = sample_.detail();
    bounded = detail;  // as the IDL bound truncates it, so a long detail is not "changed" every time
    const bool changed = state != sample_.state() || bounded != sample_.detail();
    sample_.state(state);
    sample_.detail(bounded);
    if (changed) {
        publish_locked();
    }
}

void HealthReporter::publish_locked() {
    sample_.rss_bytes(ProcessStats::rss_bytes());
    writer_.publish(sample_);
}

void HealthReporter::run() {
    ProcessStats stats;
    std::unique_lock lock(mutex_);
    while (!cv_.wait_for(lock, period_, [this] { return stop_; })) {
        sample_.cpu_pct(static_cast<float>(stats.cpu_percent()));
        publish_locked();
    }
}

}  // namespace tritonz
