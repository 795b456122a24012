// tritonz arm: asks propulsion to arm; it refuses unless pilot input is live and centred.
#include "request_verb.hpp"

namespace tritonz::cli {

void add_arm(CLI::App& app, Context& ctx) {
    add_request_verb(app, ctx, "arm", "arm the thrusters (needs live, centred pilot input)",
                     [](PilotClient& pilot, Duration timeout, const ShutdownSignal* s) { return pilot.arm(timeout, s); });
}

}  // namespace tritonz::cli
