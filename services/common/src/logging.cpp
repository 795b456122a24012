#include "tritonz/common/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <stdexcept>

namespace tritonz {

spdlog::level::level_enum parse_log_level(const std::string& text) {
    std::string name = text;
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    // spdlog maps any unknown name to "off", which would silence fatal errors too.
    static const std::map<std::string, spdlog::level::level_enum> kLevels{
        {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug},  {"info", spdlog::level::info},
        {"warn", spdlog::level::warn},   {"warning", spdlog::level::warn}, {"error", spdlog::level::err},
        {"critical", spdlog::level::critical}, {"off", spdlog::level::off}};
    if (const auto it = kLevels.find(name); it != kLevels.end()) {
        return it->second;
    }
    throw std::invalid_argument("unknown log level '" + text + "': use trace, debug, info, warn, error or off");
}

void init_logging(const std::string& service, const std::string& level) {
    std::string chosen = level;
    if (const char* env = std::getenv("TRITONZ_LOG_LEVEL"); env != nullptr && *env != '\0') {
        chosen = env;
    }
    const auto parsed = parse_log_level(chosen);
    // Colour only on a terminal: a log file or journald gets plain text.
    auto logger = spdlog::stderr_color_mt(service, spdlog::color_mode::automatic);
    logger->set_pattern("%H:%M:%S.%e [%n] %^%l%$ %v");
    logger->set_level(parsed);
    spdlog::set_default_logger(logger);
}

}  // namespace tritonz
