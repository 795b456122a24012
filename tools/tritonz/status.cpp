// tritonz status: one refreshing screen with arming, failsafe, the pilot in control, the
// thruster outputs and every process's health (a process that died shows as LOST within ~1 s).
// `--once --json` prints the same as one JSON document, for scripts and tests.
#include <fmt/format.h>
#include <unistd.h>

#include <ctime>
#include <iostream>
#include <algorithm>
#include <map>

#include "context.hpp"
#include "tritonz/runtime/latest.hpp"
#include "tritonz/runtime/message_codec.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::cli {

namespace {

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
                e.seen[{h.host().to_string(), h.pid()}] = std::chrono::steady_clock::now();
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
            out[name].processes = static_cast<int>(std::count_if(
                e.seen.begin(), e.seen.end(), [&](const auto& kv) { return now - kv.second < kProcessWindow; }));
        }
        return out;
    }

private:
    struct Entry {
        HealthRow row;
        EntityId writer;
        EntityId instance;
        std::map<std::pair<std::string, std::uint32_t>, std::chrono::steady_clock::time_point> seen;  // (host, pid)
    };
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

struct VehicleViews {
    explicit VehicleViews(Participant& p)
        : gripper(p, topics::manipulation_state), environment(p, topics::sensing_environment),
          battery(p, topics::sensing_battery), leak(p, topics::sensing_leak) {}
    Latest<msg::GripperState> gripper;
    Latest<msg::Environment> environment;
    Latest<msg::Battery> battery;
    Latest<msg::Leak> leak;
};

template <class T>
struct Seen {
    std::optional<T> value;
    std::optional<Duration> age;
    bool stale() const { return age && *age > kSensingStale; }
};
template <class T>
Seen<T> seen(const Latest<T>& l) {
    return {l.value(), l.age()};
}

struct Snapshot {
    Seen<msg::GripperState> gripper;
    Seen<msg::Environment> environment;
    Seen<msg::Battery> battery;
    Seen<msg::Leak> leak;
    std::optional<msg::PropulsionStatus> status;
    std::optional<Duration> status_age;
    std::optional<msg::ThrusterOutputs> outputs;
    std::optional<Duration> outputs_age;
    std::map<std::string, HealthRow> health;

    bool status_stale() const { return status_age && *status_age > kStaleAfter; }
    bool outputs_stale() const { return outputs_age && *outputs_age > kStaleAfter; }
};

Snapshot take(const PropulsionView& view, const VehicleViews& v, const HealthBoard& board) {
    return {seen(v.gripper), seen(v.environment), seen(v.battery), seen(v.leak), view.status(), view.status_age(),
            view.outputs(),  view.outputs_age(),  board.rows()};
}

template <class T>
std::string stale_mark(const Seen<T>& s) {
    return s.stale() ? fmt::format("STALE ({:.1f} s old) ", to_seconds(*s.age)) : "";
}

std::string render_vehicle(const Snapshot& snap) {
    std::string out;
    if (const auto& g = snap.gripper.value) {
        out += fmt::format("gripper     {}position {:.2f}  target {:.2f}  {} us{}{}{}  in control: {}  backend {}\n",
                           stale_mark(snap.gripper), g->position(), g->target(), g->pwm_us(), g->moving() ? "  moving" : "",
                           g->stalled() ? "  STALLED: holding an object" : "", g->at_end_stop() ? "  at end stop" : "",
                           source_name(g->source()), g->backend().to_string());
    } else {
        out += "gripper     no state (tritonz-manipulation not running?)\n";
    }
    if (const auto& e = snap.environment.value) {
        out += fmt::format("environment {}{}hull {:.1f} C  {:.0f} % RH  read errors {}\n", stale_mark(snap.environment),
                           e->valid() ? "" : "INVALID (sensor not answering; last good shown)  ", e->temperature_c(),
                           e->humidity_pct(), e->read_errors());
    }
    if (const auto& b = snap.battery.value) {
        out += fmt::format("battery     {}{}{:.2f} V  {:.1f} A  {:.0f} %{}  read errors {}\n", stale_mark(snap.battery),
                           b->valid() ? "" : "INVALID (ADC not answering or at a rail)  ", b->voltage_v(), b->current_a(),
                           b->remaining_pct(), b->critical() ? "  CRITICAL" : b->low() ? "  LOW" : "", b->read_errors());
    }
    if (const auto& l = snap.leak.value) {
        out += fmt::format("leak        {}{}{}{}\n", stale_mark(snap.leak),
                           l->detected() ? "LEAK DETECTED (" + l->location().to_string() + ")" : std::string("dry"),
                           l->humidity_warning() ? "  HULL HUMIDITY RISING" : "", l->valid() ? "" : "  probe INVALID");
    }
    if (!snap.environment.value && !snap.battery.value && !snap.leak.value) {
        out += "sensing     no readings (tritonz-sensing not running?)\n";
    }
    return out;
}

std::string wall_time(std::uint64_t stamp_ns) {
    const std::time_t t = static_cast<std::time_t>(stamp_ns / 1000000000ull);
    std::tm tm{};
    localtime_r(&t, &tm);
    char buf[16];
    std::strftime(buf, sizeof(buf), "%H:%M:%S", &tm);
    return buf;
}

std::string describe_event(const msg::SafetyEvent& e) {
    if (e.stamp_ns() == 0) {
        return "-";
    }
    return fmt::format("{} at {}: {}", msg::enum_short_name(e.reason()), wall_time(e.stamp_ns()), e.detail().to_string());
}

std::string render_text(const Context& ctx, const Snapshot& snap) {
    std::string out = fmt::format("TritonZ vehicle '{}', domain {}\n\n", ctx.dds.vehicle, ctx.dds.domain);
    if (const auto& s = snap.status) {
        const std::string stale =
            snap.status_stale() ? fmt::format("STALE: last status {:.1f} s ago, not the present state\n            ",
                                              to_seconds(*snap.status_age))
                                : "";
        std::string dofs;
        for (const auto d : s->unachievable_dofs()) {
            dofs += (dofs.empty() ? "" : ",") + msg::enum_short_name(d);
        }
        out += fmt::format("propulsion  {}{}   mode {}   failsafe: {}   in control: {}   gain {:.2f}   backend {}\n", stale,
                           s->armed() ? "ARMED" : "disarmed", msg::enum_short_name(s->mode()),
                           s->failsafe_active() ? msg::enum_short_name(s->failsafe_reason()) : std::string("none"),
                           source_name(s->active_source()), s->gain(), s->backend().to_string());
        out += fmt::format("            saturated: {}   cannot produce: {}   rejected commands: {}   last refusal: {}\n",
                           s->saturated() ? "yes" : "no", dofs.empty() ? "-" : dofs, s->rejected_commands(),
                           s->last_refusal().to_string().empty() ? "-" : s->last_refusal().to_string());
        out += fmt::format("            last safety event: {}\n", describe_event(s->last_event()));
    } else {
        out += "propulsion  no status (tritonz-propulsion not running?)\n";
    }
    if (const auto& o = snap.outputs) {
        out += snap.outputs_stale() ? fmt::format("thrusters   STALE ({:.1f} s old):", to_seconds(*snap.outputs_age))
                                    : std::string("thrusters  ");
        for (const auto& t : o->thrusters()) {
            out += fmt::format(" {} {:+.2f} {}us{} ", t.name().to_string(), t.effort(), t.pwm_us(), t.saturated() ? "*" : "");
        }
        out += "\n";
    }
    out += render_vehicle(snap);
    out += "\nhealth\n";
    if (snap.health.empty()) {
        out += "  (no process reports health)\n";
    }
    for (const auto& [name, row] : snap.health) {
        const auto& h = row.health;
        const std::string state = row.processes > 1 ? "DUPLICATE" : row.lost ? "LOST" : msg::enum_short_name(h.state());
        const std::string detail = row.processes > 1 ? fmt::format("{} processes of this service on one vehicle!", row.processes)
                                   : row.lost        ? "silent: process gone or unreachable"
                                                     : h.detail().to_string();
        out += fmt::format("  {:<12} {:<9} {:<40} cpu {:5.1f}%  rss {:5.1f} MB  pid {}", name, state, detail, h.cpu_pct(),
                           static_cast<double>(h.rss_bytes()) / 1e6, h.pid());
        out += h.rtps_dropped() == 0 ? "\n" : fmt::format("  MALFORMED DATAGRAMS DROPPED: {}\n", h.rtps_dropped());
    }
    return out;
}

std::string age_json(const std::optional<Duration>& age) {
    return age ? fmt::format("{:.3f}", to_seconds(*age)) : "null";
}

std::string render_json(const Context& ctx, const Snapshot& snap) {
    std::string out = fmt::format("{{\"vehicle\":\"{}\",\"domain\":{}", codec_detail::json_escape(ctx.dds.vehicle), ctx.dds.domain);
    out += ",\"propulsion\":" + (snap.status ? to_json(*snap.status) : std::string("null"));
    out += ",\"propulsion_age_s\":" + age_json(snap.status_age);
    out += std::string(",\"propulsion_stale\":") + (snap.status_stale() ? "true" : "false");
    out += ",\"thrusters\":" + (snap.outputs ? to_json(*snap.outputs) : std::string("null"));
    out += ",\"thrusters_age_s\":" + age_json(snap.outputs_age);
    out += std::string(",\"thrusters_stale\":") + (snap.outputs_stale() ? "true" : "false");
    const auto part = [&](const char* name, const auto& seen_part) {
        out += fmt::format(",\"{}\":{},\"{}_age_s\":{},\"{}_stale\":{}", name,
                           seen_part.value ? to_json(*seen_part.value) : std::string("null"), name, age_json(seen_part.age),
                           name, seen_part.stale() ? "true" : "false");
    };
    part("gripper", snap.gripper);
    part("environment", snap.environment);
    part("battery", snap.battery);
    part("leak", snap.leak);
    out += ",\"health\":[";
    bool first = true;
    for (const auto& [name, row] : snap.health) {
        out += (first ? "" : ",") + fmt::format("{{\"service\":\"{}\",\"lost\":{},\"processes\":{},\"sample\":{}}}",
                                                codec_detail::json_escape(name), row.lost ? "true" : "false",
                                                row.processes, to_json(row.health));
        first = false;
    }
    return out + "]}";
}

}  // namespace

void add_status(CLI::App& app, Context& ctx) {
    auto once = std::make_shared<bool>(false);
    auto json = std::make_shared<bool>(false);
    auto* cmd = app.add_subcommand("status", "one refreshing screen: arming, failsafe, pilot, outputs, gripper, sensing, health");
    cmd->add_flag("--once", *once, "print one snapshot after discovery and exit (exit 1 when no propulsion answers)");
    cmd->add_flag("--json", *json, "with --once: one JSON document (propulsion, thrusters, health, ages)");
    cmd->callback([&ctx, once, json] {
        if (*json && !*once) {
            fail(ctx, "status --json goes with --once");
            return;
        }
        Participant p(ctx.dds);
        PropulsionView view(p);
        VehicleViews vehicle(p);
        HealthBoard health(p);
        if (*once) {
            ctx.shutdown->wait_for(std::chrono::milliseconds(1500));
            const auto snap = take(view, vehicle, health);
            std::cout << (*json ? render_json(ctx, snap) + "\n" : render_text(ctx, snap));
            if (!snap.status) {
                ctx.exit_code = 1;
            }
            return;
        }
        // A terminal gets a refreshing screen; a pipe or file gets one snapshot after another.
        const bool tty = isatty(STDOUT_FILENO) != 0;
        while (!ctx.shutdown->wait_for(std::chrono::milliseconds(250))) {
            const auto text = render_text(ctx, take(view, vehicle, health));
            if (tty) {
                std::cout << "\033[H\033[2J" << text << "\n(Ctrl-C to quit)" << std::flush;
            } else {
                std::cout << text << "\n" << std::flush;
            }
        }
        std::cout << "\n";
    });
}

}  // namespace tritonz::cli
