#include "web_access.hpp"

#include <fmt/format.h>
#include <openssl/crypto.h>

#include <cctype>
#include <fstream>

#include "tritonz/common/config.hpp"

namespace tritonz::cli {

namespace {

bool same(const std::string& a, const std::string& b) {
    return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

}  // namespace

WebRoute classify_web_route(const std::string& method, const std::string& path) {
    // The favicon a browser asks for by itself: a 404 either way, not a refusal to log.
    if (path == "/" || path == "/index.html" || path == "/app.js" || path == "/style.css" || path == "/favicon.ico") {
        return WebRoute::Page;
    }
    if (path == "/api/session" && method == "GET") {
        return WebRoute::Session;
    }
    if (path == "/api/login" && method == "POST") {
        return WebRoute::SignIn;
    }
    if ((path == "/video.mjpg" || path == "/events" || path == "/api/gamepad") && method == "GET") {
        return WebRoute::Telemetry;
    }
    return WebRoute::Control;
}

std::string read_pilot_token(const std::string& path) {
    std::ifstream in(path);
    if (!in) {
        throw ConfigError(fmt::format("cannot read the pilot token {}: no such file or no permission", path));
    }
    std::string line;
    std::getline(in, line);
    line = trim(line);
    for (const char c : line) {
        if (!std::isgraph(static_cast<unsigned char>(c))) {
            throw ConfigError(fmt::format("the pilot token in {} has a space or a control character", path));
        }
    }
    if (line.size() < kMinTokenLength) {
        throw ConfigError(fmt::format("the pilot token in {} is {} characters; at least {} are needed",
                                      path, line.size(), kMinTokenLength));
    }
    return line;
}

WebAccess::WebAccess(std::string token, bool open_telemetry) : token_(std::move(token)), open_telemetry_(open_telemetry) {}

bool WebAccess::matches(const std::string& offered) const { return token_needed() && same(offered, token_); }

bool WebAccess::presents_token(const std::string& cookie_header, const std::string& authorization) const {
    if (!token_needed()) {
        return false;
    }
    constexpr std::string_view kBearer = "Bearer ";
    if (authorization.rfind(kBearer, 0) == 0 && matches(trim(authorization.substr(kBearer.size())))) {
        return true;
    }
    std::size_t start = 0;
    while (start < cookie_header.size()) {
        auto end = cookie_header.find(';', start);
        if (end == std::string::npos) {
            end = cookie_header.size();
        }
        const std::string pair = trim(cookie_header.substr(start, end - start));
        const auto eq = pair.find('=');
        if (eq != std::string::npos && pair.substr(0, eq) == kPilotCookie && matches(pair.substr(eq + 1))) {
            return true;
        }
        start = end + 1;
    }
    return false;
}

bool WebAccess::allows(WebRoute route, bool presents_token) const {
    if (!token_needed()) {
        return true;
    }
    switch (route) {
        case WebRoute::Page:
        case WebRoute::Session:
        case WebRoute::SignIn:
            return true;
        case WebRoute::Telemetry:
            return open_telemetry_ || presents_token;
        case WebRoute::Control:
            return presents_token;
    }
    return false;
}

std::string WebAccess::session_cookie() const {
    // HttpOnly: no script on the page reads it; SameSite=Strict: another site's page cannot make
    // this browser send it (a forged arm).
    return fmt::format("{}={}; Path=/; HttpOnly; SameSite=Strict", kPilotCookie, token_);
}

std::optional<std::string> RefusalLog::refuse(const std::string& address, const std::string& what, const std::string& why,
                                              std::chrono::steady_clock::time_point now) {
    if (by_address_.size() > 1000) {
        by_address_.clear();  // a scan from many addresses: forget them rather than grow
    }
    auto [it, first] = by_address_.try_emplace(address, Seen{now, 0});
    Seen& s = it->second;
    if (!first && now - s.said < std::chrono::seconds(1)) {
        ++s.unsaid;
        return std::nullopt;
    }
    std::string line = fmt::format("refused {} from {}: {}", what, address, why);
    if (s.unsaid > 0) {
        line += fmt::format(" ({} more refused since the last line)", s.unsaid);
    }
    s = Seen{now, 0};
    return line;
}

}  // namespace tritonz::cli
