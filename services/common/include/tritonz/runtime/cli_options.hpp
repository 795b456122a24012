#pragma once
// The data-space options every TritonZ program takes, declared once for CLI11.

#include <CLI/CLI.hpp>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {

// Adds --domain, --vehicle and --profiles to `app`, with defaults from the environment.
inline void add_dds_options(CLI::App& app, DdsOptions& options) {
    app.add_option("--domain", options.domain, "DDS domain id (env TRITONZ_DOMAIN)")
        ->check(CLI::Range(0, 232))
        ->capture_default_str();
    app.add_option("--vehicle", options.vehicle, "vehicle name; entities live in partition tritonz/<vehicle> (env TRITONZ_VEHICLE)")
        ->capture_default_str();
    app.add_option("--profiles", options.profiles_file,
                   "Fast DDS XML QoS profiles (env FASTDDS_DEFAULT_PROFILES_FILE; default: shipped LAN profile)");
}

}  // namespace tritonz
