#include "tritonz/runtime/health.hpp"

#include <spdlog/spdlog.h>

#include "tritonz/runtime/rtps_guard_transport.hpp"

#include <unistd.h>

#include <tuple>

#include "tritonz/common/process_stats.hpp"

namespace tritonz {

std::string DuplicateService::describe() const {
    return "another " + service + " (pid " + std::to_string(pid) + " on " + host + ") serves this vehicle";
}

bool yields_to(const msg::Health& self, const msg::Health& other) {
    return std::tuple(self.started_ns(), self.host().to_string(), self.pid()) >
           std::tuple(other.started_ns(), other.host().to_string(), other.pid());
}

HealthReporter::HealthReporter(Participant& participant, std::string service, Duration period)
    : period_(period), writer_(participant.make_writer(topics::system_health)) {
    sample_.service(service);  // the IDL bound (fixed_string) truncates
    sample_.state(msg::HEALTH_STARTING);
    sample_.pid(static_cast<std::uint32_t>(getpid()));
    char host[64] = {};
    gethostname(host, sizeof(host) - 1);
    sample_.host(host);
    sample_.started_ns(static_cast<std::uint64_t>(realtime_ns()));
    identity_ = sample_;
    {
        std::lock_guard lock(mutex_);
        publish_locked();
    }
    thread_ = std::thread([this] { run(); });
}

void HealthReporter::watch_for_duplicates(Participant& participant, OnDuplicate on_duplicate) {
    on_duplicate_ = std::move(on_duplicate);
    peers_ = participant.make_reader(topics::system_health, [this](const msg::Health& h) { on_peer(h); });
}

void HealthReporter::yield_to_older(Participant& participant, std::string harm) {
    watch_for_duplicates(participant, [this, harm = std::move(harm)](const DuplicateService& d) {
        spdlog::error("{}{} ({})", d.describe(), d.yields ? "; this one started later and stops" : "; the newer one stops", harm);
        if (d.yields) {
            set(msg::HEALTH_ERROR, "duplicate: " + d.describe() + "; stopping");
            std::lock_guard lock(peers_mutex_);
            yield_reason_ = d.describe() + "; this one started later and stopped";
        }
    });
}

std::optional<std::string> HealthReporter::yield_reason() const {
    std::lock_guard lock(peers_mutex_);
    return yield_reason_;
}

HealthReporter::~HealthReporter() {
    peers_.reset();  // no peer callback from here on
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

void HealthReporter::on_peer(const msg::Health& h) {
    if (h.service() != identity_.service() || (h.pid() == identity_.pid() && h.host() == identity_.host()) ||
        h.state() == msg::HEALTH_STOPPING) {
        return;
    }
    {
        std::lock_guard lock(peers_mutex_);
        if (!duplicates_told_.insert({h.host().to_string(), h.pid()}).second) {
            return;
        }
    }
    const DuplicateService d{identity_.service().to_string(), h.host().to_string(), h.pid(), yields_to(identity_, h)};
    if (on_duplicate_) {
        on_duplicate_(d);
    }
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
    sample_.rtps_dropped(rtps_datagrams_dropped());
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
