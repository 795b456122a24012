#pragma once
// The data-space options every TritonZ program takes, declared once for CLI11.

#include <CLI/CLI.hpp>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {

// Exit codes of every TritonZ program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// Prints CLI11's message for a parse error and gives the exit code: 0 for --help and --version,
// kExitUsage for every usage error (CLI11's own codes are 105-114).
inline int usage_exit(const CLI::App& app, const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
}

// Fast DDS logs only errors from here on (its warnings, e.g. about deadlines, would clutter a
// tool's output meant for people).
void dds_log_errors_only();

// Adds --domain, --vehicle and --profiles to `app`, with defaults from the environment.
inline void add_dds_options(CLI::App& app, DdsOptions& options) {
    app.add_option("--domain", options.domain, "DDS domain id (env TRITONZ_DOMAIN)")
        ->check(CLI::Range(0, 232))
        ->capture_default_str();
    app.add_option("--vehicle", options.vehicle, "vehicle name; entities live in partition tritonz/<vehicle> (env TRITONZ_VEHICLE)")
        ->capture_default_str();
    app.add_option("--profiles", options.profiles_file,
                   "QoS profiles: lan, tether, or a Fast DDS XML file (env TRITONZ_PROFILE, "
                   "FASTDDS_DEFAULT_PROFILES_FILE; default: lan)");
}

}  // namespace tritonz
