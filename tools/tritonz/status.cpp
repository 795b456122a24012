// tritonz status: one refreshing screen with arming, failsafe, the pilot in control, the
// thruster outputs and every process's health (a process that died shows as LOST within ~1 s).
#include <fmt/format.h>

#include <iostream>
#include <map>

#include "pilot_link.hpp"
#include "tritonz/runtime/message_fields.hpp"

namespace tritonz::cli {

namespace {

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
                e.health = h;
                e.writer = meta.writer;
                e.instance = meta.instance;
                e.lost = false;
            },
            events);
    }

    std::string render() const {
        std::lock_guard lock(mutex_);
        if (entries_.empty()) {
            return "  (no process reports health)\n";
        }
        std::string out;
        for (const auto& [name, e] : entries_) {
            const auto& h = e.health;
            std::string state = e.lost ? "LOST" : msg::enum_short_name(h.state());
            out += fmt::format("  {:<12} {:<9} {:<40} cpu {:5.1f}%  rss {:5.1f} MB  pid {}\n", name, state,
                               e.lost ? "silent: process gone or unreachable" : h.detail().to_string(),
                               h.cpu_pct(), static_cast<double>(h.rss_bytes()) / 1e6, h.pid());
        }
        return out;
    }

private:
    struct Entry {
        msg::Health health;
        EntityId writer;
        EntityId instance;
        bool lost = false;
    };
    // Alive again shows through the next sample; here only losses matter.
    template <class Pred> void mark_lost(Pred pred) {
        std::lock_guard lock(mutex_);
        for (auto& [name, e] : entries_) {
            if (pred(e) && e.health.state() != msg::HEALTH_STOPPING) {
                e.lost = true;
            }
        }
    }
    mutable std::mutex mutex_;
    std::map<std::string, Entry> entries_;
    Reader<msg::Health> reader_;
};

std::string render(const Context& ctx, const PropulsionView& view, const HealthBoard& health) {
    std::string out = fmt::format("TritonZ vehicle '{}', domain {}\n\n", ctx.dds.vehicle, ctx.dds.domain);
    if (const auto s = view.status()) {
        std::string dofs;
        for (const auto d : s->unachievable_dofs()) {
            dofs += (dofs.empty() ? "" : ",") + msg::enum_short_name(d);
        }
        out += fmt::format("propulsion  {}   failsafe: {}   in control: {}   gain {:.2f}   backend {}\n",
                           s->armed() ? "ARMED" : "disarmed",
                           s->failsafe_active() ? msg::enum_short_name(s->failsafe_reason()) : std::string("none"),
                           source_name(s->active_source()), s->gain(), s->backend().to_string());
        out += fmt::format("            saturated: {}   cannot produce: {}   rejected commands: {}   last refusal: {}\n",
                           s->saturated() ? "yes" : "no", dofs.empty() ? "-" : dofs, s->rejected_commands(),
                           s->last_refusal().to_string().empty() ? "-" : s->last_refusal().to_string());
    } else {
        out += "propulsion  no status (tritonz-propulsion not running?)\n";
    }
    if (const auto o = view.outputs()) {
        out += "thrusters  ";
        for (const auto& t : o->thrusters()) {
            out += fmt::format(" {} {:+.2f} {}us{} ", t.name().to_string(), t.effort(), t.pwm_us(), t.saturated() ? "*" : "");
        }
        out += "\n";
    }
    out += "\nhealth\n" + health.render();
    return out;
}

}  // namespace

void add_status(CLI::App& app, Context& ctx) {
    auto once = std::make_shared<bool>(false);
    auto* cmd = app.add_subcommand("status", "one refreshing screen: arming, failsafe, pilot, outputs, health");
    cmd->add_flag("--once", *once, "print one snapshot after discovery and exit");
    cmd->callback([&ctx, once] {
        Participant p(ctx.dds);
        PropulsionView view(p);
        HealthBoard health(p);
        if (*once) {
            ctx.shutdown->wait_for(std::chrono::milliseconds(1500));
            std::cout << render(ctx, view, health);
            return;
        }
        while (!ctx.shutdown->wait_for(std::chrono::milliseconds(250))) {
            std::cout << "\033[H\033[2J" << render(ctx, view, health) << "\n(Ctrl-C to quit)" << std::flush;
        }
        std::cout << "\n";
    });
}

}  // namespace tritonz::cli
