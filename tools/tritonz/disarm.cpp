// tritonz disarm: all thrusters to neutral, now.
#include "request_verb.hpp"

namespace tritonz::cli {

void add_disarm(CLI::App& app, Context& ctx) {
    add_request_verb(app, ctx, "disarm", "disarm the thrusters: neutral on every output",
                     [](PilotClient& pilot, Duration timeout, const ShutdownSignal* s) { return pilot.disarm(timeout, s); });
}

}  // namespace tritonz::cli
