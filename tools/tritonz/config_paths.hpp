#pragma once
// Where the topside's own files are looked for, first match wins: the user's
// ($XDG_CONFIG_HOME or ~/.config)/tritonz/NAME, then the machine's /etc/tritonz/NAME.

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace tritonz::cli {

inline std::optional<std::filesystem::path> find_config_file(const std::string& name) {
    std::filesystem::path candidates[2];
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg != nullptr && *xdg != '\0') {
        candidates[0] = std::filesystem::path(xdg) / "tritonz" / name;
    } else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
        candidates[0] = std::filesystem::path(home) / ".config" / "tritonz" / name;
    }
    candidates[1] = std::filesystem::path("/etc/tritonz") / name;
    for (const auto& c : candidates) {
        std::error_code ec;
        if (!c.empty() && std::filesystem::exists(c, ec)) {
            return c;
        }
    }
    return std::nullopt;
}

}  // namespace tritonz::cli
