#pragma once
// What `tritonz status` and `tritonz web` show of the vehicle: the latest of every state and
// telemetry topic with its age, and health per service; as one JSON document for scripts.

#include <algorithm>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "compass.hpp"
#include "tritonz/common/link_quality.hpp"
#include "tritonz/runtime/latest.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::cli {

// Propulsion publishes status at 10 Hz and outputs at 50 Hz; older than this, a value is no
// longer the vehicle's present state (the process is frozen, dead or out of reach).
constexpr Duration kStaleAfter = std::chrono::milliseconds(1500);

struct HealthRow {
    msg::Health health;
    bool lost = false;
    int processes = 1;  // more than one: the same service runs twice on this vehicle
};

// Health comes at 1 Hz; a process heard within this long still counts as running.
constexpr auto kProcessWindow = std::chrono::seconds(3);

class HealthBoard {
public:
    explicit HealthBoard(Participant& p) {
        // Two ways to see a process die: its writer's liveliness lease, and its health instance
        // missing the 1.5 s deadline. Fast DDS 2.9 can miss a lost lease while another process's
        // writers stay alive, so the deadline is what makes "gone within about a second" hold.
        ReaderEvents events;
        events.on_liveliness_changed = [this](int, int, const EntityId& writer) {
            forget_process(writer);
            mark_lost([&](const Entry& e) { return e.writer == writer; });
        };
        events.on_deadline_missed = [this](const EntityId& instance) {
            mark_lost([&](const Entry& e) { return e.instance == instance; });
        };
        reader_ = p.make_reader(
            topics::system_health,
            [this](const msg::Health& h, const SampleMeta& meta) {
                std::lock_guard lock(mutex_);
                auto& e = entries_[h.service().to_string()];
                e.row.health = h;
                e.row.lost = false;
                e.seen[{h.host().to_string(), h.pid()}] = {std::chrono::steady_clock::now(), meta.writer, h.hdr().stamp_ns(),
                                                           h.started_ns()};
                e.writer = meta.writer;
                e.instance = meta.instance;
            },
            events);
    }

    std::map<std::string, HealthRow> rows() const {
        std::lock_guard lock(mutex_);
        std::map<std::string, HealthRow> out;
        const auto now = std::chrono::steady_clock::now();
        for (const auto& [name, e] : entries_) {
            out[name] = e.row;
            out[name].processes = static_cast<int>(std::count_if(e.seen.begin(), e.seen.end(), [&](const auto& kv) {
                return now - kv.second.at < kProcessWindow && !superseded(e, kv.first.first, kv.second);
            }));
        }
        return out;
    }

private:
    struct Process {
        std::chrono::steady_clock::time_point at;  // its latest health sample, here
        EntityId writer;
        std::uint64_t last_stamp_ns;  // that sample's stamp, on its host's clock
        std::uint64_t started_ns;
    };
    struct Entry {
        HealthRow row;
        EntityId writer;
        EntityId instance;
        std::map<std::pair<std::string, std::uint32_t>, Process> seen;  // (host, pid)
    };
    // A process on the same host whose successor started after its last sample: it died (or
    // froze) and was replaced, it does not run beside the new one. A second process started
    // while the first still reports is a duplicate. Same host only: both stamps on one clock.
    static bool superseded(const Entry& e, const std::string& host, const Process& p) {
        return std::any_of(e.seen.begin(), e.seen.end(), [&](const auto& kv) {
            return kv.first.first == host && kv.second.started_ns > p.last_stamp_ns;
        });
    }
    // A process whose writer lost its liveliness is gone: it is not a second instance beside the
    // one that replaced it (a restart under systemd showed DUPLICATE for the window's length).
    void forget_process(const EntityId& writer) {
        std::lock_guard lock(mutex_);
        for (auto& [name, e] : entries_) {
            std::erase_if(e.seen, [&](const auto& kv) { return kv.second.writer == writer; });
        }
    }
    // Alive again shows through the next sample; here only losses matter.
    template <class Pred> void mark_lost(Pred pred) {
        std::lock_guard lock(mutex_);
        for (auto& [name, e] : entries_) {
            if (pred(e) && e.row.health.state() != msg::HEALTH_STOPPING) {
                e.row.lost = true;
            }
        }
    }
    mutable std::mutex mutex_;
    std::map<std::string, Entry> entries_;
    Reader<msg::Health> reader_;
};

// The gripper and sensing, as they last reported (gripper at 20 Hz, environment at 1 Hz,
// battery at 2 Hz, leak at 1 Hz): older than kSensingStale, shown as stale.
constexpr Duration kSensingStale = std::chrono::milliseconds(3000);
// Depth and attitude (25 and 50 Hz), what a pilot holds a depth by: stale after a second.
constexpr Duration kNavigationStale = std::chrono::milliseconds(1000);

// The link to the vehicle from here, measured on propulsion's 50 Hz outputs.
class TetherMonitor {
public:
    explicit TetherMonitor(Participant& p)
        : reader_(p.make_reader(topics::propulsion_thrusters, [this](const msg::ThrusterOutputs& o, const SampleMeta& meta) {
              std::lock_guard lock(mutex_);
              quality_.on_sample(o.hdr().seq(), meta.source_stamp_ns, meta.reception_stamp_ns, clock_.now());
          })) {}
    struct View {
        std::optional<double> loss_pct;
        std::optional<Duration> since_last;
        std::optional<std::int64_t> clock_offset_ns;
        bool lost = false, offset_warning = false;
    };
    // A propulsion is matched but nothing arrived yet (as Latest<T>::pending).
    bool pending() const {
        // The reader's matched count outside mutex_: a sample's callback holds the reader's lock
        // and then takes mutex_, so asking the reader under mutex_ deadlocked `status --once`
        // (caught by system_rtps_flood's bounded run: the main thread in get_subscription_matched_status,
        // the listener thread waiting for mutex_).
        const bool matched = reader_.matched_writers() > 0;
        std::lock_guard lock(mutex_);
        return matched && !quality_.since_last(clock_.now());
    }
    View view() const {
        std::lock_guard lock(mutex_);
        const auto now = clock_.now();
        return {quality_.loss_pct(now), quality_.since_last(now), quality_.clock_offset_ns(), quality_.lost(now),
                quality_.offset_warning()};
    }

private:
    mutable std::mutex mutex_;
    SteadyClock clock_;
    LinkQuality quality_;
    Reader<msg::ThrusterOutputs> reader_;  // last: its callback uses the above
};

struct VehicleViews {
    explicit VehicleViews(Participant& p)
        : gripper(p, topics::manipulation_state), environment(p, topics::sensing_environment),
          battery(p, topics::sensing_battery), leak(p, topics::sensing_leak), link(p, topics::gateway_link),
          video(p, topics::video_setting), depth(p, topics::sensing_depth), attitude(p, topics::sensing_attitude),
          navigation(p, topics::sim_ground_truth), tether(p) {}
    Latest<msg::GripperState> gripper;
    Latest<msg::Environment> environment;
    Latest<msg::Battery> battery;
    Latest<msg::Leak> leak;
    Latest<msg::LinkStatus> link;
    Latest<msg::VideoSetting> video;
    // The vehicle's depth sensor and IMU, as sensing reads them.
    Latest<msg::Depth> depth;
    Latest<msg::Attitude> attitude;
    // The simulator's ground truth, where a simulator runs: what the sensors should read.
    Latest<msg::VehicleState> navigation;
    TetherMonitor tether;
    bool pending() const {
        return gripper.pending() || environment.pending() || battery.pending() || leak.pending() || link.pending() ||
               video.pending() || depth.pending() || attitude.pending() || navigation.pending() || tether.pending();
    }
};

template <class T>
struct Seen {
    std::optional<T> value;
    std::optional<Duration> age;
    Duration limit = kSensingStale;
    bool stale() const { return age && *age > limit; }
};
template <class T>
Seen<T> seen(const Latest<T>& l, Duration limit = kSensingStale) {
    return {l.value(), l.age(), limit};
}

struct Snapshot {
    Seen<msg::GripperState> gripper;
    Seen<msg::Environment> environment;
    Seen<msg::Battery> battery;
    Seen<msg::Leak> leak;
    Seen<msg::LinkStatus> link;
    Seen<msg::VideoSetting> video;
    Seen<msg::Depth> depth;
    Seen<msg::Attitude> attitude;
    Seen<msg::VehicleState> navigation;
    std::optional<msg::PropulsionStatus> status;
    std::optional<Duration> status_age;
    std::optional<msg::ThrusterOutputs> outputs;
    std::optional<Duration> outputs_age;
    std::map<std::string, HealthRow> health;
    TetherMonitor::View tether;

    bool status_stale() const { return status_age && *status_age > kStaleAfter; }
    // The vehicle services other than propulsion that report health now: with any of them heard,
    // propulsion's silent outputs mean propulsion is gone, not the link.
    std::vector<std::string> others_answering() const {
        std::vector<std::string> out;
        for (const auto& [name, row] : health) {
            if (name != "propulsion" && !row.lost && row.health.state() != msg::HEALTH_STOPPING) {
                out.push_back(name);
            }
        }
        return out;
    }
    bool link_lost() const { return tether.lost && others_answering().empty(); }
    bool propulsion_silent() const { return tether.lost && !others_answering().empty(); }
    bool outputs_stale() const { return outputs_age && *outputs_age > kStaleAfter; }
};

Snapshot take(const PropulsionView& view, const VehicleViews& v, const HealthBoard& board);

// The snapshot as one JSON document: `tritonz status --once --json` and the web page's telemetry.
std::string render_json(const std::string& vehicle, int domain, const Snapshot& snap);

}  // namespace tritonz::cli
