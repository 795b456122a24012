#pragma once
// yaml-cpp accepts a mapping with the same key twice and lookups see only the first, so
// `rate_hz: 50` then `rate_hz: 10` would silently run at 50 with the second never checked.
// Every YAML that TritonZ reads (config files, `topic pub` values) goes through this check.

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>

namespace tritonz {

struct DuplicateKey {
    std::string path;  // "control.pilot_timeout_s"
    int first_line;    // 1-based; 0 when unknown
    int second_line;
};

std::optional<DuplicateKey> find_duplicate_key(const YAML::Node& node);

}  // namespace tritonz
