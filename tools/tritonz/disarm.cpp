// tritonz disarm: all thrusters to neutral, now.
#include "request_verb.hpp"

namespace tritonz::cli {

void add_disarm(CLI::App& app, Context& ctx) {
    add_request_verb(app, ctx, "disarm", "disarm the thrusters: neutral on every output",
                     [] { return PilotRequest{msg::ARM_ACTION_DISARM}; });
}

}  // namespace tritonz::cli
