#pragma once
// What `tritonz arm`, `disarm` and `mode` share: one request through the pilot client, the
// answer printed, exit 1 with propulsion's reason on refusal.

#include <functional>

#include "context.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::cli {

// Registers verb `name`; `request` says what it asks (read when the verb runs, after parsing).
CLI::App* add_request_verb(CLI::App& app, Context& ctx, const std::string& name, const std::string& description,
                           std::function<PilotRequest()> request);

}  // namespace tritonz::cli
