// tritonz mode NAME: asks propulsion for a control mode; it refuses what the vehicle cannot do.
#include "request_verb.hpp"

#include <algorithm>
#include <cctype>

#include "tritonz/runtime/message_fields.hpp"

namespace tritonz::cli {

void add_mode(CLI::App& app, Context& ctx) {
    auto name = std::make_shared<std::string>();
    auto* cmd = add_request_verb(app, ctx, "mode", "request a control mode: manual, depth-hold, heading-hold or stabilize (both holds)", [name] {
        const msg::VehicleMode mode = *name == "depth-hold"     ? msg::VEHICLE_MODE_DEPTH_HOLD
                                      : *name == "heading-hold" ? msg::VEHICLE_MODE_HEADING_HOLD
                                      : *name == "stabilize"    ? msg::VEHICLE_MODE_STABILIZE
                                                                : msg::VEHICLE_MODE_MANUAL;
        return PilotRequest{msg::ARM_ACTION_SET_MODE, mode};
    });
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
