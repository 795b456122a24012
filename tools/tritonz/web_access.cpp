#include "web_access.hpp"

#include <fmt/format.h>
#include <openssl/crypto.h>
#include <openssl/rand.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>

#include "tritonz/common/config.hpp"

namespace tritonz::cli {

namespace {

bool same(const std::string& a, const std::string& b) {
    return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    const auto e = s.find_last_not_of(" \t\r");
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
        if (!std::isalnum(static_cast<unsigned char>(c)) && std::string_view("+/=-_.~").find(c) == std::string_view::npos) {
            throw ConfigError(fmt::format("the pilot token in {} has a '{}': only letters, digits and + / = - _ . ~ "
                                          "(base64, as `head -c 18 /dev/urandom | base64` makes one)",
                                          path, std::isprint(static_cast<unsigned char>(c)) ? std::string(1, c) : "control character"));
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
    // The scheme's name is case-insensitive (RFC 9110, section 11.1).
    constexpr std::string_view kBearer = "bearer ";
    std::string scheme = authorization.substr(0, kBearer.size());
    std::transform(scheme.begin(), scheme.end(), scheme.begin(), [](unsigned char c) { return std::tolower(c); });
    if (scheme == kBearer && matches(trim(authorization.substr(kBearer.size())))) {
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
        if (eq != std::string::npos && pair.substr(0, eq) == kPilotCookie) {
            const std::string offered = pair.substr(eq + 1);
            std::lock_guard lock(mutex_);
            for (const auto& s : sessions_) {
                if (same(offered, s)) {
                    return true;
                }
            }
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

std::string WebAccess::start_session(bool https) {
    std::array<unsigned char, 24> bytes{};
    if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) {
        throw std::runtime_error("no random bytes from OpenSSL for a session");
    }
    std::string id;
    for (const unsigned char b : bytes) {
        id += fmt::format("{:02x}", b);
    }
    {
        std::lock_guard lock(mutex_);
        sessions_.push_back(id);
        while (sessions_.size() > kMaxSessions) {
            sessions_.pop_front();
        }
    }
    // HttpOnly: no script on the page reads it; SameSite=Strict: another site's page cannot make
    // this browser send it; Secure over HTTPS: never sent over plain HTTP.
    return fmt::format("{}={}; Path=/; HttpOnly; SameSite=Strict{}", kPilotCookie, id, https ? "; Secure" : "");
}

bool same_origin(const std::string& origin_header, const std::string& host_header, bool https) {
    if (origin_header.empty()) {
        return true;
    }
    return origin_header == (https ? "https://" : "http://") + host_header;
}

std::string loggable(const std::string& text) {
    std::string out;
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u == 0x7f || c == '"' || c == '\\') {
            out += fmt::format("\\x{:02x}", u);
        } else {
            out += c;
        }
    }
    return out.size() > 200 ? out.substr(0, 200) + "..." : out;
}

std::optional<std::string> RefusalLog::refuse(const std::string& address, const std::string& what, const std::string& why,
                                              std::chrono::steady_clock::time_point now) {
    if (by_address_.size() > 1000) {
        by_address_.clear();  // a scan from many addresses: forget them rather than grow
    }
    // One account per address and reason: a page's flood of drives without the token does not
    // hide a forged form from the same host.
    auto [it, first] = by_address_.try_emplace(address + '\n' + why, Seen{now, 0});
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
