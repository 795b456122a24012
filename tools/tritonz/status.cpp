// tritonz status: one refreshing screen with arming, failsafe, the pilot in control, the
// thruster outputs and every process's health (a process that died shows as LOST within ~1 s).
// `--once --json` prints the same as one JSON document, for scripts and tests.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <ctime>
#include <iostream>
#include <algorithm>
#include <map>

#include "context.hpp"
#include "vehicle_modes.hpp"
#include "vehicle_snapshot.hpp"
#include "tritonz/runtime/latest.hpp"
#include "tritonz/runtime/message_codec.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::cli {

namespace {

template <class T>
std::string stale_mark(const Seen<T>& s) {
    return s.stale() ? fmt::format("STALE ({:.1f} s old) ", to_seconds(*s.age)) : "";
}

// The link to the vehicle, as pilots of other ROV software ask for it: loud when telemetry stops.
// Telemetry is propulsion's outputs; with other vehicle services still heard, their silence is
// propulsion's, and the pilot is told which service to look at.
std::string render_tether(const Snapshot& snap) {
    const auto& t = snap.tether;
    if (!t.since_last) {
        return "tether      no telemetry from the vehicle yet\n";
    }
    if (snap.propulsion_silent()) {
        return fmt::format("tether      up ({} answer)  *** PROPULSION SILENT: no thruster outputs for {:.1f} s ***\n",
                           fmt::join(snap.others_answering(), ", "), to_seconds(*t.since_last));
    }
    if (t.lost) {
        return fmt::format("tether      *** LINK LOST: no telemetry from the vehicle for {:.1f} s ***\n", to_seconds(*t.since_last));
    }
    std::string clock = "-";
    if (t.clock_offset_ns) {
        const double s = static_cast<double>(*t.clock_offset_ns) / 1e9;
        clock = fmt::format("vehicle {}{:.3f} s from this host{}", s >= 0 ? "+" : "", s,
                            t.offset_warning ? " (WARNING: clocks disagree; nothing depends on them, but logs will)" : "");
    }
    return fmt::format("tether      telemetry {:.0f} ms ago  loss {}  clock {}\n", to_seconds(*t.since_last) * 1e3,
                       t.loss_pct ? fmt::format("{:.1f} %", *t.loss_pct) : std::string("-"), clock);
}

// How long a process has run: a restart (systemd's, after a kill or a stalled watchdog) shows as a
// young process with a new pid. The start is stamped on the vehicle's clock, read through the
// estimated offset so a wrong topside clock does not make it up.
std::string uptime(const msg::Health& h, const TetherMonitor::View& t) {
    const auto vehicle_now = static_cast<std::int64_t>(realtime_ns()) + t.clock_offset_ns.value_or(0);
    const double s = static_cast<double>(vehicle_now - static_cast<std::int64_t>(h.started_ns())) / 1e9;
    if (h.started_ns() == 0 || s < 0) return "-";
    if (s < 60) return fmt::format("{:.1f} s", s);
    if (s < 3600) return fmt::format("{:.0f} min", s / 60);
    return fmt::format("{:.1f} h", s / 3600);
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
    if (const auto& d = snap.depth.value) {
        out += fmt::format("depth       {}{}{:.2f} m  {:.0f} hPa  water {:.1f} C  read errors {}\n", stale_mark(snap.depth),
                           d->valid() ? "" : "INVALID (pressure sensor not answering or out of range)  ", d->depth_m(),
                           d->pressure_pa() / 100, d->water_temperature_c(), d->read_errors());
    } else {
        out += "depth       no reading (no depth sensor configured, or tritonz-sensing not running)\n";
    }
    if (const auto& a = snap.attitude.value) {
        out += fmt::format("attitude    {}{}heading {:03d} deg  roll {:+.1f}  pitch {:+.1f} deg  yaw rate {:+.1f} deg/s  "
                           "calibration sys {} gyro {} accel {} mag {}  read errors {}\n",
                           stale_mark(snap.attitude), a->valid() ? "" : "INVALID (IMU not answering or out of range)  ",
                           compass_deg(a->heading_rad()), a->roll_rad() * 180.0 / M_PI, a->pitch_rad() * 180.0 / M_PI,
                           a->yaw_rate_radps() * 180.0 / M_PI, a->calibration_system(), a->calibration_gyro(),
                           a->calibration_accel(), a->calibration_mag(), a->read_errors());
    } else {
        out += "attitude    no reading (no IMU configured, or tritonz-sensing not running)\n";
    }
    if (const auto& n = snap.navigation.value) {
        // Heading as a compass reads, 0-359; the state's heading is [-pi, pi].
        out += fmt::format("simulator   {}depth {:.2f} m  heading {:03d} deg  yaw rate {:+.1f} deg/s  (ground truth)\n",
                           stale_mark(snap.navigation), n->depth_m(), compass_deg(n->heading_rad()),
                           n->yaw_rate_radps() * 180.0 / M_PI);
    }
    out += render_tether(snap);
    // Shown only where a gateway runs: a vehicle without the handheld is not missing anything.
    if (const auto& k = snap.link.value) {
        const auto errors = k->crc_errors() + k->cobs_errors() + k->short_frames() + k->oversized_frames() + k->version_errors();
        if (k->frames_received() == 0) {
            // No RSSI or loss to show: there has been no packet to measure them on.
            out += fmt::format("handheld    {}NEVER HEARD  no button frame since the gateway started  bad frames {}\n",
                               stale_mark(snap.link), errors);
        } else {
            const float age_ms = k->last_frame_age_ms();
            out += fmt::format("handheld    {}{}  loss {:.0f} %  rssi {} dBm  crc errors {}  frames {}  last frame {}  "
                               "lost {}  ignored {}  reboots {}  other bad frames {}\n",
                               stale_mark(snap.link), k->connected() ? "connected" : "NOT HEARD", k->loss_pct(), k->rssi_dbm(),
                               k->crc_errors(), k->frames_received(),
                               age_ms < 0 ? std::string("never") : fmt::format("{:.1f} s ago", age_ms / 1000.0),
                               k->frames_lost(), k->old_frames(), k->handheld_reboots(), errors - k->crc_errors());
        }
    }
    // Shown only where a camera runs.
    if (const auto& v = snap.video.value) {
        out += fmt::format("video       {}{} {}x{} at {:.0f} fps  quality {}  level {}/{}{}  {:.0f} of {:.0f} kB/s  encode {:.1f} ms\n",
                           stale_mark(snap.video), v->backend().to_string(), v->width(), v->height(), v->fps(),
                           v->jpeg_quality(), v->level(), std::max(1, v->levels() - 1),
                           v->level() > 0 ? " (" + v->reason().to_string() + ")" : std::string(), v->sent_bytes_per_s() / 1e3,
                           v->budget_bytes_per_s() / 1e3, v->encode_ms());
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
    const std::string security = ctx.dds.keys_dir.empty()
                                     ? std::string("DDS Security off")
                                     : fmt::format("DDS Security on (node '{}', keys {})", ctx.dds.node.empty() ? "topside" : ctx.dds.node,
                                                   ctx.dds.keys_dir);
    std::string out = fmt::format("TritonZ vehicle '{}', domain {}, {}\n\n", ctx.dds.vehicle, ctx.dds.domain, security);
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
                           describe_in_control(*s), s->gain(), s->backend().to_string());
        out += fmt::format("            saturated: {}   cannot produce: {}   rejected commands: {}   last refusal: {}\n",
                           s->saturated() ? "yes" : "no", dofs.empty() ? "-" : dofs, s->rejected_commands(),
                           s->last_refusal().to_string().empty() ? "-" : s->last_refusal().to_string());
        if (s->mode() != msg::VEHICLE_MODE_MANUAL || s->holding_depth_on_pilot_loss()) {
            // A hold runs only armed and outside a failsafe; a target before the arm is not the
            // one it will hold (arming holds where the vehicle is).
            const bool running = s->armed() && (!s->failsafe_active() || s->holding_depth_on_pilot_loss());
            std::string hold;
            if (!s->armed()) {
                hold = "engages at the arm, where the vehicle is   ";
            } else if (!running) {
                hold = "paused by the failsafe   ";
            } else {
                if (holds_depth(s->mode()) || s->holding_depth_on_pilot_loss()) {
                    hold += fmt::format("depth target {:.2f} m, error {:+.2f} m   ", s->depth_target_m(), s->depth_error_m());
                }
                if (holds_heading(s->mode())) {
                    hold += fmt::format("heading target {:03d} deg, error {:+.1f} deg   ", compass_deg(s->heading_target_rad()),
                                        s->heading_error_rad() * 180.0 / M_PI);
                }
            }
            out += fmt::format("            hold: {}heave feed-forward {:+.2f}{}\n", hold, s->heave_feed_forward(),
                               s->holding_depth_on_pilot_loss() ? "   PILOT LOST: HOLDING DEPTH until the disarm" : "");
        }
        out += fmt::format("            last safety event: {}   {} by: {}\n", describe_event(s->last_event()),
                           s->armed() ? "armed" : "disarmed",
                           s->armed_state_by().to_string().empty() ? std::string("-") : "'" + s->armed_state_by().to_string() + "'");
    } else {
        // Without keys, a secure vehicle looks exactly like an absent one: say both.
        out += ctx.dds.keys_dir.empty()
                   ? "propulsion  no status (tritonz-propulsion not running, or the vehicle requires DDS Security keys: TRITONZ_KEYS)\n"
                   : "propulsion  no status (tritonz-propulsion not running, or these keys are not the vehicle's)\n";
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
        out += fmt::format("  {:<12} {:<9} {:<40} cpu {:5.1f}%  rss {:5.1f} MB  pid {}  up {}", name, state, detail,
                           h.cpu_pct(), static_cast<double>(h.rss_bytes()) / 1e6, h.pid(),
                           row.lost ? std::string("-") : uptime(h, snap.tether));  // a lost process's clock is not running
        out += h.rtps_dropped() == 0 ? "\n" : fmt::format("  MALFORMED DATAGRAMS DROPPED: {}\n", h.rtps_dropped());
    }
    return out;
}

// With DDS Security on, over a lossy link the handshake and secure discovery outlast --once's
// 1.5 s: wait on while propulsion is heard and its authentication has not failed.
void wait_for_secure_bring_up(ShutdownSignal& shutdown, const Participant& p, const PropulsionView& view) {
    const auto until = std::chrono::steady_clock::now() + kSecureBringUp;
    bool told = false;
    while (!view.status() && std::chrono::steady_clock::now() < until) {
        if (!still_bringing_up(heard_propulsion(p))) {
            return;
        }
        if (!told) {
            std::cerr << "tritonz: status: authenticating with the vehicle...\n";
            told = true;
        }
        if (shutdown.wait_for(std::chrono::milliseconds(100))) {
            return;
        }
    }
}

}  // namespace

void add_status(CLI::App& app, Context& ctx) {
    auto once = std::make_shared<bool>(false);
    auto json = std::make_shared<bool>(false);
    auto* cmd = app.add_subcommand("status", "one refreshing screen: arming, failsafe, pilot, outputs, gripper, sensing, health");
    cmd->add_flag("--once", *once, "print one snapshot after discovery and exit (exit 1 when no propulsion answers)");
    cmd->add_flag("--json", *json, "with --once: one JSON document (propulsion, thrusters, health, ages)");
    auto interval_s = std::make_shared<double>(0.25);
    cmd->add_option("--interval", *interval_s, "seconds between snapshots (a log or a pipe reads better at a few seconds)")
        ->check(checks::in_range(0.05, 3600.0))
        ->capture_default_str();
    cmd->callback([&ctx, once, json, interval_s] {
        if (*json && !*once) {
            usage_fail(ctx, "status --json goes with --once");
            return;
        }
        Participant p(ctx.dds);
        PropulsionView view(p);
        VehicleViews vehicle(p);
        HealthBoard health(p);
        if (*once) {
            // 1.5 s for discovery; then up to 1.5 s more for 1 Hz topics whose writer matched late.
            ctx.shutdown->wait_for(std::chrono::milliseconds(1500));
            if (!ctx.dds.keys_dir.empty()) {
                wait_for_secure_bring_up(*ctx.shutdown, p, view);
            }
            for (int i = 0; i < 15 && vehicle.pending() && !ctx.shutdown->wait_for(std::chrono::milliseconds(100)); ++i) {
            }
            const auto snap = take(view, vehicle, health);
            std::cout << (*json ? render_json(ctx.dds.vehicle, ctx.dds.domain, snap) + "\n" : render_text(ctx, snap));
            if (!snap.status) {
                ctx.exit_code = 1;
            }
            return;
        }
        // A terminal gets a refreshing screen; a pipe or file gets one snapshot after another.
        const bool tty = isatty(STDOUT_FILENO) != 0;
        while (!ctx.shutdown->wait_for(from_seconds(*interval_s))) {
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
