#pragma once
// Headless Chromium driven over its DevTools protocol through --remote-debugging-pipe (fd 3 in,
// fd 4 out, one JSON message per NUL): no WebSocket, no driver package. For the web page's
// system test and the video benchmark; it knows just enough JSON to read its own answers.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>

namespace tritonz::browser {

class CdpBrowser {
public:
    // Starts Chromium with a fresh profile in `profile_dir`; throws std::runtime_error when it cannot.
    explicit CdpBrowser(const std::string& profile_dir, const std::string& binary = "chromium");
    ~CdpBrowser();
    CdpBrowser(const CdpBrowser&) = delete;
    CdpBrowser& operator=(const CdpBrowser&) = delete;

    // Opens a page (a tab) at `url` and attaches to it. `preload`, if not empty, runs in the page
    // before any of its own scripts (a test's stand-in for a browser API, e.g. a scripted gamepad).
    void open(const std::string& url, const std::string& preload = "");
    // Evaluates `js` in the page; the value as JSON text ("true", "3", "\"text\""), or nullopt
    // when it threw or the browser did not answer.
    std::optional<std::string> eval(const std::string& js);
    // Polls `js` every 100 ms until it is true; false after `timeout`.
    bool wait_true(const std::string& js, std::chrono::milliseconds timeout);
    // A real click (mouse pressed and released) at the centre of the element `selector` names.
    // With `hold`, the button stays down that long before it is released (hold-to-move).
    bool click(const std::string& selector, std::chrono::milliseconds hold = std::chrono::milliseconds(0));
    // A key typed on the page (keydown then keyup, as a keyboard sends them), e.g. "x", "+".
    bool type_key(const std::string& key);
    // The page's viewport, as a window of that size shows it (the 800x600 laptop of a pilot).
    bool set_viewport(int width, int height);
    // Closes the page the way a pilot closes the tab.
    void close_page();

private:
    std::optional<std::string> call(const std::string& method, const std::string& params_json, bool in_page);
    void send_raw(const std::string& message);
    std::optional<std::string> read_reply(int id, std::chrono::milliseconds timeout);

    pid_t pid_ = -1;
    int to_browser_ = -1;
    int from_browser_ = -1;
    int next_id_ = 1;
    std::string session_;
    std::string target_;
    std::string inbox_;
};

// The JSON string literal for `text` (quotes included).
std::string json_string(const std::string& text);

}  // namespace tritonz::browser
