#pragma once
// Who may drive through `tritonz web`. On localhost the page is open, as before. Listening
// beyond it, a pilot token (a file written at install, /etc/tritonz/web.token) is needed for
// every control call, and for video, telemetry and the gamepad mapping unless the operator opens
// those to anyone on the network. The page's files and the sign-in stay open: they are how a
// pilot gets the token in. A browser then presents a session: a random value the sign-in set as
// a cookie (an <img> or EventSource cannot send a header; the token itself never travels again);
// a script presents the token as "Authorization: Bearer <token>". A POST from another origin's
// page (a form aimed at the vehicle from a site in the pilot's browser) is refused, token or not.

#include <chrono>
#include <deque>
#include <map>
#include <mutex>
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

// The token from its file: one line of at least kMinTokenLength characters of base64 or its URL
// form (A-Z a-z 0-9 + / = - _ . ~: what a cookie or a header carries unchanged). A ConfigError
// naming the file otherwise.
std::string read_pilot_token(const std::string& path);

class WebAccess {
public:
    // An empty token: no access control (the page on localhost).
    WebAccess(std::string token, bool open_telemetry);

    bool token_needed() const { return !token_.empty(); }
    bool open_telemetry() const { return open_telemetry_; }
    // The request's Cookie holds a session this server gave, or its Authorization the token
    // (each compared in constant time).
    bool presents_token(const std::string& cookie_header, const std::string& authorization) const;
    bool allows(WebRoute route, bool presents_token) const;
    // True when `offered` (a sign-in's field) is the token.
    bool matches(const std::string& offered) const;
    // A new session and the Set-Cookie value that carries it (Secure when served over HTTPS).
    // The newest kMaxSessions are kept; a restart forgets them all (the page signs in again).
    std::string start_session(bool https);
    static constexpr std::size_t kMaxSessions = 32;

private:
    std::string token_;
    bool open_telemetry_;
    mutable std::mutex mutex_;
    std::deque<std::string> sessions_;
};

// A POST is the page's own, or a script's, when it names no Origin (curl, a script) or the one
// it was sent to ("http://" or "https://" + Host). A form another site's page sends to the
// vehicle names that site: refused, so a page in the pilot's browser cannot arm the vehicle.
bool same_origin(const std::string& origin_header, const std::string& host_header, bool https);

// A request's path for a log line: control characters and quotes escaped (a path is the
// caller's text, and a newline in it would forge a second line).
std::string loggable(const std::string& text);

// Refused calls, logged without letting a page that posts 20 commands a second flood the log:
// the first refusal from an address for a reason is said at once, later ones at most once a
// second with the count of those not said.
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
