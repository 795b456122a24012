// tritonz arm: asks propulsion to arm; it refuses unless pilot input is live and centred.
#include "request_verb.hpp"

namespace tritonz::cli {

void add_arm(CLI::App& app, Context& ctx) {
    add_request_verb(app, ctx, "arm", "arm the thrusters (needs live, centred pilot input)",
                     [] { return PilotRequest{msg::ARM_ACTION_ARM}; });
}

}  // namespace tritonz::cli
