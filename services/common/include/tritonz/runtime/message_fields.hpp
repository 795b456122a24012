#pragma once
// Field-by-field description of every IDL type, for code that handles samples generically
// (`tritonz topic echo/pub`, tests). One visit_fields per struct, found by ADL; a visitor is
// called as v(name, member) or v(name, member, Range): the Range is the IDL comment's [min, max]
// for numbers, or the IDL bound of a sequence. String bounds are in the generated type
// (fixed_string<N>) and not repeated here.
//
// When a field is added to an .idl file, add it here too: tests/unit/idl_contract_test.cpp reads
// idl/*.idl and fails on any member, range, bound or enumerator that differs from this file.

#include <array>
#include <string>
#include <span>
#include <string_view>

#include "tritonz/runtime/topics.hpp"

namespace tritonz {

struct Range {
    double min;
    double max;  // for strings and sequences: the IDL bound on length
};

}  // namespace tritonz

namespace tritonz::msg {

inline constexpr std::array<std::string_view, 6> kPilotSourceNames{
    "PILOT_SOURCE_NONE", "PILOT_SOURCE_TOPSIDE", "PILOT_SOURCE_WEB",
    "PILOT_SOURCE_HANDHELD", "PILOT_SOURCE_AUTOPILOT", "PILOT_SOURCE_TEST"};
inline std::span<const std::string_view> enum_names(PilotSource) { return kPilotSourceNames; }

inline constexpr std::array<std::string_view, 4> kVehicleModeNames{
    "VEHICLE_MODE_MANUAL", "VEHICLE_MODE_DEPTH_HOLD", "VEHICLE_MODE_HEADING_HOLD", "VEHICLE_MODE_STABILIZE"};
inline std::span<const std::string_view> enum_names(VehicleMode) { return kVehicleModeNames; }

inline constexpr std::array<std::string_view, 3> kArmActionNames{
    "ARM_ACTION_DISARM", "ARM_ACTION_ARM", "ARM_ACTION_SET_MODE"};
inline std::span<const std::string_view> enum_names(ArmAction) { return kArmActionNames; }

inline constexpr std::array<std::string_view, 11> kFailsafeReasonNames{
    "FAILSAFE_NONE", "FAILSAFE_PILOT_LOSS", "FAILSAFE_LEAK",
    "FAILSAFE_LOW_BATTERY", "FAILSAFE_OVER_TEMPERATURE", "FAILSAFE_OUTPUT_FAULT", "FAILSAFE_DUPLICATE_SERVICE",
    "FAILSAFE_CRITICAL_BATTERY", "FAILSAFE_SENSING_LOST", "FAILSAFE_CONTROL_STALL",
    "FAILSAFE_PROPULSION_RESTART"};
inline std::span<const std::string_view> enum_names(FailsafeReason) { return kFailsafeReasonNames; }

inline constexpr std::array<std::string_view, 4> kDofNames{"DOF_SURGE", "DOF_SWAY", "DOF_HEAVE", "DOF_YAW"};
inline std::span<const std::string_view> enum_names(Dof) { return kDofNames; }

inline constexpr std::array<std::string_view, 4> kGripperActionNames{
    "GRIPPER_ACTION_STOP", "GRIPPER_ACTION_OPEN", "GRIPPER_ACTION_CLOSE", "GRIPPER_ACTION_POSITION"};
inline std::span<const std::string_view> enum_names(GripperAction) { return kGripperActionNames; }

inline constexpr std::array<std::string_view, 3> kSimLeakNames{"SIM_LEAK_KEEP", "SIM_LEAK_DRY", "SIM_LEAK_FLOODING"};
inline std::span<const std::string_view> enum_names(SimLeak) { return kSimLeakNames; }

inline constexpr std::array<std::string_view, 3> kVideoEncodingNames{
    "VIDEO_ENCODING_JPEG", "VIDEO_ENCODING_MONO8", "VIDEO_ENCODING_BGR8"};
inline std::span<const std::string_view> enum_names(VideoEncoding) { return kVideoEncodingNames; }

inline constexpr std::array<std::string_view, 5> kHealthStateNames{
    "HEALTH_STARTING", "HEALTH_OK", "HEALTH_DEGRADED", "HEALTH_ERROR", "HEALTH_STOPPING"};
inline std::span<const std::string_view> enum_names(HealthState) { return kHealthStateNames; }

// The enumerator's name without its type prefix: PILOT_SOURCE_TOPSIDE -> TOPSIDE, for people.
template <class E> std::string enum_short_name(E value) {
    const auto names = enum_names(value);
    const auto i = static_cast<std::size_t>(value);
    if (i >= names.size()) {
        return std::to_string(i);
    }
    // Every enumerator of a type shares the prefix up to the last '_' common to all of them.
    std::string_view n = names[i];
    std::size_t common = n.size();
    for (const auto other : names) {
        std::size_t k = 0;
        while (k < common && k < other.size() && other[k] == n[k]) {
            ++k;
        }
        common = k;
    }
    const auto cut = n.substr(0, common).rfind('_');
    return std::string(cut == std::string_view::npos ? n : n.substr(cut + 1));
}

constexpr Range kUnit{-1.0, 1.0};
constexpr Range kFraction{0.0, 1.0};

template <class V> void visit_fields(V& v, Header& m) {
    v("stamp_ns", m.stamp_ns());
    v("seq", m.seq());
}

template <class V> void visit_fields(V& v, PilotCommand& m) {
    v("hdr", m.hdr());
    v("surge", m.surge(), kUnit);
    v("sway", m.sway(), kUnit);
    v("heave", m.heave(), kUnit);
    v("yaw", m.yaw(), kUnit);
    v("gain", m.gain(), kFraction);
    v("source", m.source());
}

template <class V> void visit_fields(V& v, ArmRequest& m) {
    v("hdr", m.hdr());
    v("action", m.action());
    v("mode", m.mode());
    v("source", m.source());
    v("requester", m.requester());
    v("request_id", m.request_id());
    v("set_depth_target", m.set_depth_target());
    v("depth_target_m", m.depth_target_m(), Range{0, 300});
    v("set_heading_target", m.set_heading_target());
    v("heading_target_rad", m.heading_target_rad(), Range{0, 6.29});
}

template <class V> void visit_fields(V& v, ThrusterOutput& m) {
    v("name", m.name());
    v("effort", m.effort(), kUnit);
    v("pwm_us", m.pwm_us());
    v("saturated", m.saturated());
}

template <class V> void visit_fields(V& v, ThrusterOutputs& m) {
    v("hdr", m.hdr());
    v("armed", m.armed());
    v("thrusters", m.thrusters(), Range{0, 12});
    v("command_seq", m.command_seq());
}

template <class V> void visit_fields(V& v, PropulsionStatus& m) {
    v("hdr", m.hdr());
    v("armed", m.armed());
    v("mode", m.mode());
    v("failsafe_active", m.failsafe_active());
    v("failsafe_reason", m.failsafe_reason());
    v("active_source", m.active_source());
    v("gain", m.gain(), kFraction);
    v("saturated", m.saturated());
    v("unachievable_dofs", m.unachievable_dofs(), Range{0, 4});
    v("last_refusal", m.last_refusal());
    v("last_request_id", m.last_request_id());
    v("rejected_commands", m.rejected_commands());
    v("backend", m.backend());
    v("last_event", m.last_event());
    v("recent_answers", m.recent_answers(), Range{0, 4});
    v("in_control_by", m.in_control_by());
    v("in_control_strength", m.in_control_strength());
    v("armed_state_by", m.armed_state_by());
    v("depth_target_m", m.depth_target_m(), Range{-10, 300});
    v("depth_error_m", m.depth_error_m(), Range{-310, 310});
    v("heading_target_rad", m.heading_target_rad(), Range{0, 6.29});
    v("heading_error_rad", m.heading_error_rad(), Range{-3.15, 3.15});
    v("heave_feed_forward", m.heave_feed_forward(), Range{-1, 1});
    v("holding_depth_on_pilot_loss", m.holding_depth_on_pilot_loss());
}

template <class V> void visit_fields(V& v, RequestAnswer& m) {
    v("request_id", m.request_id());
    v("accepted", m.accepted());
    v("refusal", m.refusal());
}

template <class V> void visit_fields(V& v, SafetyEvent& m) {
    v("stamp_ns", m.stamp_ns());
    v("reason", m.reason());
    v("disarmed", m.disarmed());
    v("detail", m.detail());
}

template <class V> void visit_fields(V& v, GripperCommand& m) {
    v("hdr", m.hdr());
    v("action", m.action());
    v("position", m.position(), kFraction);
    v("speed", m.speed(), kFraction);
    v("source", m.source());
}

template <class V> void visit_fields(V& v, GripperState& m) {
    v("hdr", m.hdr());
    v("position", m.position(), kFraction);
    v("target", m.target(), kFraction);
    v("pwm_us", m.pwm_us());
    v("moving", m.moving());
    v("stalled", m.stalled());
    v("at_end_stop", m.at_end_stop());
    v("feedback", m.feedback());
    v("source", m.source());
    v("backend", m.backend());
}

template <class V> void visit_fields(V& v, Environment& m) {
    v("hdr", m.hdr());
    v("temperature_c", m.temperature_c(), Range{-40, 125});
    v("humidity_pct", m.humidity_pct(), Range{0, 100});
    v("valid", m.valid());
    v("read_errors", m.read_errors());
}

template <class V> void visit_fields(V& v, Battery& m) {
    v("hdr", m.hdr());
    v("voltage_v", m.voltage_v(), Range{0, 60});
    v("current_a", m.current_a(), Range{-200, 200});
    v("remaining_pct", m.remaining_pct(), Range{0, 100});
    v("low", m.low());
    v("critical", m.critical());
    v("valid", m.valid());
    v("read_errors", m.read_errors());
}

template <class V> void visit_fields(V& v, Leak& m) {
    v("hdr", m.hdr());
    v("detected", m.detected());
    v("humidity_warning", m.humidity_warning());
    v("valid", m.valid());
    v("location", m.location());
}

template <class V> void visit_fields(V& v, VehicleState& m) {
    v("hdr", m.hdr());
    v("time_s", m.time_s());
    v("north_m", m.north_m());
    v("east_m", m.east_m());
    v("depth_m", m.depth_m());
    v("heading_rad", m.heading_rad(), Range{-3.14159266, 3.14159266});
    v("surge_mps", m.surge_mps());
    v("sway_mps", m.sway_mps());
    v("heave_mps", m.heave_mps());
    v("yaw_rate_radps", m.yaw_rate_radps());
    v("scenario", m.scenario());
}

template <class V> void visit_fields(V& v, SimControl& m) {
    v("hdr", m.hdr());
    v("reset", m.reset());
    v("scenario", m.scenario());
    v("leak", m.leak());
    v("battery_pct", m.battery_pct(), Range{0, 100});
    v("gripper_object", m.gripper_object(), Range{-1, 1});
}

template <class V> void visit_fields(V& v, Depth& m) {
    v("hdr", m.hdr());
    v("depth_m", m.depth_m(), Range{-10, 300});
    v("pressure_pa", m.pressure_pa(), Range{0, 3100000});
    v("water_temperature_c", m.water_temperature_c(), Range{-5, 45});
    v("valid", m.valid());
    v("read_errors", m.read_errors());
}

template <class V> void visit_fields(V& v, Attitude& m) {
    v("hdr", m.hdr());
    v("roll_rad", m.roll_rad(), Range{-3.15, 3.15});
    v("pitch_rad", m.pitch_rad(), Range{-3.15, 3.15});
    v("heading_rad", m.heading_rad(), Range{0, 6.29});
    v("yaw_rate_radps", m.yaw_rate_radps(), Range{-35, 35});
    v("calibration_system", m.calibration_system(), Range{0, 3});
    v("calibration_gyro", m.calibration_gyro(), Range{0, 3});
    v("calibration_accel", m.calibration_accel(), Range{0, 3});
    v("calibration_mag", m.calibration_mag(), Range{0, 3});
    v("valid", m.valid());
    v("read_errors", m.read_errors());
}

template <class V> void visit_fields(V& v, SimSensors& m) {
    v("hdr", m.hdr());
    v("battery_v", m.battery_v(), Range{0, 60});
    v("battery_current_a", m.battery_current_a(), Range{-200, 200});
    v("hull_temperature_c", m.hull_temperature_c(), Range{-40, 125});
    v("hull_humidity_pct", m.hull_humidity_pct(), Range{0, 100});
    v("leak_probe_wet", m.leak_probe_wet());
    v("gripper_position", m.gripper_position(), kFraction);
    v("gripper_contact", m.gripper_contact());
}

template <class V> void visit_fields(V& v, SimNavigation& m) {
    v("hdr", m.hdr());
    v("pressure_pa", m.pressure_pa(), Range{0, 3100000});
    v("water_temperature_c", m.water_temperature_c(), Range{-5, 45});
    v("heading_deg", m.heading_deg(), Range{0, 360});
    v("roll_deg", m.roll_deg(), Range{-180, 180});
    v("pitch_deg", m.pitch_deg(), Range{-180, 180});
    v("yaw_rate_dps", m.yaw_rate_dps(), Range{-2000, 2000});
}

template <class V> void visit_fields(V& v, VideoFrame& m) {
    v("hdr", m.hdr());
    v("encoding", m.encoding());
    v("width", m.width());
    v("height", m.height());
    v("capture_stamp_ns", m.capture_stamp_ns());
    v("data", m.data(), Range{0, 262144});
}

template <class V> void visit_fields(V& v, Detection& m) {
    v("label", m.label());
    v("confidence", m.confidence(), kFraction);
    v("x", m.x(), kFraction);
    v("y", m.y(), kFraction);
    v("width", m.width(), kFraction);
    v("height", m.height(), kFraction);
}

template <class V> void visit_fields(V& v, Detections& m) {
    v("hdr", m.hdr());
    v("frame_seq", m.frame_seq());
    v("objects", m.objects(), Range{0, 32});
}

template <class V> void visit_fields(V& v, VideoFeedback& m) {
    v("hdr", m.hdr());
    v("receiver", m.receiver());
    v("window_ms", m.window_ms());
    v("received", m.received());
    v("lost", m.lost());
    v("late", m.late());
    v("latency_p50_ms", m.latency_p50_ms());
}

template <class V> void visit_fields(V& v, VideoSetting& m) {
    v("hdr", m.hdr());
    v("backend", m.backend());
    v("width", m.width());
    v("height", m.height());
    v("fps", m.fps());
    v("jpeg_quality", m.jpeg_quality(), Range{1, 100});
    v("level", m.level());
    v("levels", m.levels());
    v("budget_bytes_per_s", m.budget_bytes_per_s());
    v("sent_bytes_per_s", m.sent_bytes_per_s());
    v("encode_ms", m.encode_ms());
    v("reason", m.reason());
}

template <class V> void visit_fields(V& v, LinkStatus& m) {
    v("hdr", m.hdr());
    v("link", m.link());
    v("connected", m.connected());
    v("loss_pct", m.loss_pct(), Range{0, 100});
    v("rtt_ms", m.rtt_ms());
    v("rssi_dbm", m.rssi_dbm());
    v("crc_errors", m.crc_errors());
    v("cobs_errors", m.cobs_errors());
    v("short_frames", m.short_frames());
    v("oversized_frames", m.oversized_frames());
    v("version_errors", m.version_errors());
    v("unknown_types", m.unknown_types());
    v("frames_received", m.frames_received());
    v("frames_lost", m.frames_lost());
    v("old_frames", m.old_frames());
    v("handheld_reboots", m.handheld_reboots());
    v("last_frame_age_ms", m.last_frame_age_ms());
}

template <class V> void visit_fields(V& v, Health& m) {
    v("service", m.service());
    v("hdr", m.hdr());
    v("state", m.state());
    v("detail", m.detail());
    v("cpu_pct", m.cpu_pct());
    v("rss_bytes", m.rss_bytes());
    v("pid", m.pid());
    v("host", m.host());
    v("started_ns", m.started_ns());
    v("rtps_dropped", m.rtps_dropped());
}

}  // namespace tritonz::msg
