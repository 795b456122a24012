#pragma once
#include <spdlog/spdlog.h>

#include <string>

namespace tritonz {

// One stderr logger per process, named after the service, so journald lines say who spoke.
// `level` is an spdlog level name (trace, debug, info, warn, error, off); TRITONZ_LOG_LEVEL overrides.
void init_logging(const std::string& service, const std::string& level = "info");

}  // namespace tritonz
