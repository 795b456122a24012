// tritonz disarm: all thrusters to neutral, now.
#include "pilot_link.hpp"

namespace tritonz::cli {

void add_disarm(CLI::App& app, Context& ctx) {
    add_arming_verb(app, ctx, "disarm", "disarm the thrusters: neutral on every output", msg::ARM_ACTION_DISARM);
}

}  // namespace tritonz::cli
