// tritonz mode NAME: asks propulsion for a control mode; it refuses what the vehicle cannot do.
#include "request_verb.hpp"
#include "vehicle_modes.hpp"

#include <algorithm>
#include <cctype>
#include <numbers>

#include "tritonz/runtime/message_fields.hpp"

namespace tritonz::cli {

void add_mode(CLI::App& app, Context& ctx) {
    auto name = std::make_shared<std::string>();
    auto depth_m = std::make_shared<std::optional<double>>();
    auto heading_deg = std::make_shared<std::optional<double>>();
    auto* cmd = add_request_verb(app, ctx, "mode", "request a control mode: manual, depth-hold, heading-hold or stabilize (both holds)",
                                 [name, depth_m, heading_deg] {
        PilotRequest r{msg::ARM_ACTION_SET_MODE, mode_from_name(*name).value_or(msg::VEHICLE_MODE_MANUAL)};
        r.depth_target_m = *depth_m;
        if (*heading_deg) {
            r.heading_target_rad = **heading_deg * std::numbers::pi / 180;
        }
        return r;
    });
    cmd->add_option("--depth", *depth_m, "hold this depth in metres instead of the present one (armed, a depth-holding mode)")
        ->check(checks::in_range(0.0, 300.0));
    cmd->add_option("--heading", *heading_deg, "hold this heading in degrees from north instead of the present one (armed, a heading-holding mode)")
        ->check(checks::in_range(0.0, 360.0));
    cmd->add_option("mode", *name, "manual, depth-hold, heading-hold or stabilize")
        ->required()
        ->transform(CLI::Validator(
            [](std::string& text) {
                std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
                return std::string{};
            },
            ""))
        ->check(checks::one_of({"manual", "depth-hold", "heading-hold", "stabilize"}));
}

}  // namespace tritonz::cli
