#include "tritonz/common/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>

namespace tritonz {

void init_logging(const std::string& service, const std::string& level) {
    auto logger = spdlog::stderr_color_mt(service);
    logger->set_pattern("%H:%M:%S.%e [%n] %^%l%$ %v");
    std::string chosen = level;
    if (const char* env = std::getenv("TRITONZ_LOG_LEVEL"); env != nullptr && *env != '\0') {
        chosen = env;
    }
    logger->set_level(spdlog::level::from_str(chosen));
    spdlog::set_default_logger(logger);
}

}  // namespace tritonz
