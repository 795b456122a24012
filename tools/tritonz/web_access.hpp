#pragma once
// Who may drive through `tritonz web`. On localhost the page is open, as before. Listening
// beyond it, a pilot token (a file written at install, /etc/tritonz/web.token) is needed for
// every control call, and for video, telemetry and the gamepad mapping unless the operator opens
// those to anyone on the network. The page's files and the sign-in stay open: they are how a
// pilot gets the token in. A browser presents the token as the cookie the sign-in set (an <img>
// or EventSource cannot send a header); a script as "Authorization: Bearer <token>".

#include <chrono>
#include <map>
#include <optional>
#include <string>

namespace tritonz::cli {

enum class WebRoute {
    Page,       // index.html, app.js, style.css, "/", favicon.ico
    Session,    // GET /api/session: whether a token is needed and whether this caller has it
    SignIn,     // POST /api/login
    Telemetry,  // /video.mjpg, /events, /api/gamepad
    Control,    // every other /api/ call, and anything not known
};
WebRoute classify_web_route(const std::string& method, const std::string& path);

inline constexpr const char* kPilotCookie = "tritonz_pilot";
inline constexpr std::size_t kMinTokenLength = 16;

// The token from its file: one line, at least kMinTokenLength printable characters without
// spaces. A ConfigError naming the file otherwise.
std::string read_pilot_token(const std::string& path);

class WebAccess {
public:
    // An empty token: no access control (the page on localhost).
    WebAccess(std::string token, bool open_telemetry);

    bool token_needed() const { return !token_.empty(); }
    bool open_telemetry() const { return open_telemetry_; }
    // The request's Cookie and Authorization headers hold the token (compared in constant time).
    bool presents_token(const std::string& cookie_header, const std::string& authorization) const;
    bool allows(WebRoute route, bool presents_token) const;
    // True when `offered` (a sign-in's field) is the token.
    bool matches(const std::string& offered) const;
    // The Set-Cookie value a successful sign-in answers with.
    std::string session_cookie() const;

private:
    std::string token_;
    bool open_telemetry_;
};

// Refused calls, logged without letting a page that posts 20 commands a second flood the log:
// the first refusal from an address is said at once, later ones at most once a second with the
// count of those not said.
class RefusalLog {
public:
    // The line to log for this refusal, or nothing when it is counted for a later line.
    std::optional<std::string> refuse(const std::string& address, const std::string& what, const std::string& why,
                                      std::chrono::steady_clock::time_point now);

private:
    struct Seen {
        std::chrono::steady_clock::time_point said;
        int unsaid = 0;
    };
    std::map<std::string, Seen> by_address_;
};

}  // namespace tritonz::cli
