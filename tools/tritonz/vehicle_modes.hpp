#pragma once
// Propulsion's modes as the CLI's surfaces name and read them: one list of names for `tritonz
// mode` and the web page's /api/mode, one rule for which axes a mode holds.
#include <optional>
#include <string>

#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::cli {

// "manual", "depth-hold", "heading-hold", "stabilize"; nullopt for anything else.
inline std::optional<msg::VehicleMode> mode_from_name(const std::string& name) {
    if (name == "manual") return msg::VEHICLE_MODE_MANUAL;
    if (name == "depth-hold") return msg::VEHICLE_MODE_DEPTH_HOLD;
    if (name == "heading-hold") return msg::VEHICLE_MODE_HEADING_HOLD;
    if (name == "stabilize") return msg::VEHICLE_MODE_STABILIZE;
    return std::nullopt;
}
inline bool holds_depth(msg::VehicleMode m) { return m == msg::VEHICLE_MODE_DEPTH_HOLD || m == msg::VEHICLE_MODE_STABILIZE; }
inline bool holds_heading(msg::VehicleMode m) { return m == msg::VEHICLE_MODE_HEADING_HOLD || m == msg::VEHICLE_MODE_STABILIZE; }

}  // namespace tritonz::cli
