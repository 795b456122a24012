// tritonz mode NAME: asks propulsion for a control mode; it refuses what the vehicle cannot do.
#include "request_verb.hpp"
#include "tritonz/runtime/message_fields.hpp"

namespace tritonz::cli {

void add_mode(CLI::App& app, Context& ctx) {
    auto mode = std::make_shared<msg::VehicleMode>(msg::VEHICLE_MODE_MANUAL);
    auto* cmd = add_request_verb(app, ctx, "mode", "request a control mode: manual, depth-hold or heading-hold",
                                 [mode] { return PilotRequest{msg::ARM_ACTION_SET_MODE, *mode}; });
    const std::map<std::string, msg::VehicleMode> names{{"manual", msg::VEHICLE_MODE_MANUAL},
                                                        {"depth-hold", msg::VEHICLE_MODE_DEPTH_HOLD},
                                                        {"heading-hold", msg::VEHICLE_MODE_HEADING_HOLD}};
    cmd->add_option("name", *mode, "manual, depth-hold or heading-hold")
        ->required()
        ->transform(CLI::CheckedTransformer(names, CLI::ignore_case));
}

}  // namespace tritonz::cli
