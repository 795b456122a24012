#include "vehicle_snapshot.hpp"

#include <fmt/format.h>

#include "tritonz/runtime/message_codec.hpp"

namespace tritonz::cli {

Snapshot take(const PropulsionView& view, const VehicleViews& v, const HealthBoard& board) {
    return {seen(v.gripper), seen(v.environment), seen(v.battery), seen(v.leak), seen(v.link), seen(v.video),
            seen(v.depth, kNavigationStale), seen(v.attitude, kNavigationStale), seen(v.navigation),
            view.status(), view.status_age(),
            view.outputs(),  view.outputs_age(),  board.rows(), v.tether.view()};
}


std::string age_json(const std::optional<Duration>& age) {
    return age ? fmt::format("{:.3f}", to_seconds(*age)) : "null";
}

std::string render_json(const std::string& vehicle, int domain, const Snapshot& snap) {
    std::string out = fmt::format("{{\"vehicle\":\"{}\",\"domain\":{}", codec_detail::json_escape(vehicle), domain);
    out += ",\"propulsion\":" + (snap.status ? to_json(*snap.status) : std::string("null"));
    // Who drives in the words every surface uses (describe_in_control), not rebuilt by each page.
    out += ",\"in_control\":" + (snap.status ? "\"" + codec_detail::json_escape(describe_in_control(*snap.status)) + "\""
                                                : std::string("null"));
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
    part("link", snap.link);
    part("video", snap.video);
    part("depth", snap.depth);
    part("attitude", snap.attitude);
    part("navigation", snap.navigation);
    // As a compass reads it, so that no page converts the radians its own way: the vehicle's IMU,
    // null unless the reading is fresh and valid.
    const auto& a = snap.attitude;
    out += ",\"heading_deg\":" +
           (a.value && a.value->valid() && !a.stale() ? std::to_string(compass_deg(a.value->heading_rad())) : std::string("null"));
    const auto& t = snap.tether;
    const auto opt = [](const auto& v, auto f) { return v ? fmt::format("{:.1f}", f(*v)) : std::string("null"); };
    out += fmt::format(",\"tether\":{{\"lost\":{},\"propulsion_silent\":{},\"loss_pct\":{},\"telemetry_age_ms\":{},\"clock_offset_ms\":{},\"clock_offset_warning\":{}}}",
                       snap.link_lost() ? "true" : "false", snap.propulsion_silent() ? "true" : "false", opt(t.loss_pct, [](double d) { return d; }),
                       opt(t.since_last, [](Duration d) { return to_seconds(d) * 1e3; }),
                       opt(t.clock_offset_ns, [](std::int64_t n) { return static_cast<double>(n) / 1e6; }),
                       t.offset_warning ? "true" : "false");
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


}  // namespace tritonz::cli
