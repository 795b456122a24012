#pragma once
#include <spdlog/spdlog.h>

#include <string>

namespace tritonz {

// One stderr logger per process, named after the service, so journald lines say who spoke.
// `level` is trace, debug, info, warn, error or off, in any case; TRITONZ_LOG_LEVEL overrides.
// Throws std::invalid_argument for any other name.
void init_logging(const std::string& service, const std::string& level = "info");
spdlog::level::level_enum parse_log_level(const std::string& text);

}  // namespace tritonz
