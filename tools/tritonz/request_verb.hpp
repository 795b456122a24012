#pragma once
// What `tritonz arm`, `disarm` and `mode` share: one request through the pilot client, the
// answer printed, exit 1 with propulsion's reason on refusal.

#include <functional>

#include "context.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::cli {

using Request = std::function<RequestResult(PilotClient&, Duration timeout, const ShutdownSignal*)>;

// Registers verb `name` (its options are added by `configure`, if given).
CLI::App* add_request_verb(CLI::App& app, Context& ctx, const std::string& name, const std::string& description,
                           Request request);

}  // namespace tritonz::cli
