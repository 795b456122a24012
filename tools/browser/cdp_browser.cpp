#include "cdp_browser.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

namespace tritonz::browser {

std::string json_string(const std::string& text) {
    std::string out = "\"";
    for (const unsigned char c : text) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\r': out += "\\r"; break;
            case '\t': out += "\\t"; break;
            default:
                if (c < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", c);
                    out += buf;
                } else {
                    out += static_cast<char>(c);
                }
        }
    }
    return out + "\"";
}

namespace {

// The JSON string that starts at text[pos] (a '"'), unescaped; ASCII escapes are all we ask of it.
std::string read_json_string(const std::string& text, std::size_t pos) {
    std::string out;
    for (std::size_t i = pos + 1; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '"') {
            break;
        }
        if (c != '\\' || i + 1 >= text.size()) {
            out += c;
            continue;
        }
        const char e = text[++i];
        switch (e) {
            case 'n': out += '\n'; break;
            case 't': out += '\t'; break;
            case 'r': out += '\r'; break;
            case 'b': out += '\b'; break;
            case 'f': out += '\f'; break;
            case 'u':
                if (i + 4 < text.size()) {
                    const long cp = std::strtol(text.substr(i + 1, 4).c_str(), nullptr, 16);
                    out += cp < 0x80 ? static_cast<char>(cp) : '?';
                    i += 4;
                }
                break;
            default: out += e;
        }
    }
    return out;
}

// The string value of "key" in a flat reply, or "".
std::string string_field(const std::string& reply, const std::string& key) {
    const auto k = reply.find("\"" + key + "\":\"");
    return k == std::string::npos ? "" : read_json_string(reply, k + key.size() + 3);
}

}  // namespace

CdpBrowser::CdpBrowser(const std::string& profile_dir, const std::string& binary) {
    int in_pipe[2], out_pipe[2];
    if (pipe(in_pipe) != 0 || pipe(out_pipe) != 0) {
        throw std::runtime_error("cannot make the DevTools pipes");
    }
    pid_ = fork();
    if (pid_ < 0) {
        throw std::runtime_error("cannot fork for chromium");
    }
    if (pid_ == 0) {
        // The browser reads commands on fd 3 and writes answers on fd 4.
        dup2(in_pipe[0], 3);
        dup2(out_pipe[1], 4);
        const std::string log = profile_dir + "/chromium.log";
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
        }
        for (int f = 5; f < 1024; ++f) {
            close(f);
        }
        const std::string user_dir = "--user-data-dir=" + profile_dir;
        execlp(binary.c_str(), binary.c_str(), "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
               "--no-default-browser-check", "--disable-extensions", "--disable-background-networking",
               "--remote-debugging-pipe", "--window-size=1400,1000", user_dir.c_str(), "about:blank",
               static_cast<char*>(nullptr));
        _exit(127);
    }
    close(in_pipe[0]);
    close(out_pipe[1]);
    to_browser_ = in_pipe[1];
    from_browser_ = out_pipe[0];
    signal(SIGPIPE, SIG_IGN);
    if (!call("Browser.getVersion", "{}", false)) {
        throw std::runtime_error("chromium did not answer on its DevTools pipe (see " + profile_dir + "/chromium.log)");
    }
}

CdpBrowser::~CdpBrowser() {
    if (pid_ > 0) {
        send_raw("{\"id\":999999,\"method\":\"Browser.close\"}");
        for (int i = 0; i < 50; ++i) {
            if (waitpid(pid_, nullptr, WNOHANG) == pid_) {
                pid_ = -1;
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
        if (pid_ > 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
    if (to_browser_ >= 0) {
        close(to_browser_);
    }
    if (from_browser_ >= 0) {
        close(from_browser_);
    }
}

void CdpBrowser::send_raw(const std::string& message) {
    std::string m = message;
    m.push_back('\0');
    std::size_t done = 0;
    while (done < m.size()) {
        const ssize_t n = write(to_browser_, m.data() + done, m.size() - done);
        if (n <= 0) {
            return;
        }
        done += static_cast<std::size_t>(n);
    }
}

std::optional<std::string> CdpBrowser::read_reply(int id, std::chrono::milliseconds timeout) {
    const std::string prefix = "{\"id\":" + std::to_string(id) + ",";
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
        // Every complete message in the inbox: events are skipped, our answer returned.
        for (auto nul = inbox_.find('\0'); nul != std::string::npos; nul = inbox_.find('\0')) {
            std::string message = inbox_.substr(0, nul);
            inbox_.erase(0, nul + 1);
            if (message.rfind(prefix, 0) == 0) {
                return message;
            }
        }
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) {
            return std::nullopt;
        }
        pollfd p{from_browser_, POLLIN, 0};
        if (poll(&p, 1, static_cast<int>(left.count())) <= 0) {
            continue;
        }
        char buf[65536];
        const ssize_t n = read(from_browser_, buf, sizeof buf);
        if (n <= 0) {
            return std::nullopt;  // the browser went away
        }
        inbox_.append(buf, static_cast<std::size_t>(n));
    }
}

std::optional<std::string> CdpBrowser::call(const std::string& method, const std::string& params_json, bool in_page) {
    const int id = next_id_++;
    std::string m = "{\"id\":" + std::to_string(id) + ",\"method\":\"" + method + "\",\"params\":" + params_json;
    if (in_page) {
        m += ",\"sessionId\":\"" + session_ + "\"";
    }
    send_raw(m + "}");
    auto reply = read_reply(id, std::chrono::seconds(20));
    if (!reply || reply->find("\"error\":") != std::string::npos) {
        return std::nullopt;
    }
    return reply;
}

void CdpBrowser::open(const std::string& url, const std::string& preload) {
    const auto created = call("Target.createTarget", "{\"url\":" + json_string(preload.empty() ? url : "about:blank") + "}", false);
    target_ = created ? string_field(*created, "targetId") : "";
    if (target_.empty()) {
        throw std::runtime_error("chromium could not open " + url);
    }
    const auto attached = call("Target.attachToTarget", "{\"targetId\":\"" + target_ + "\",\"flatten\":true}", false);
    session_ = attached ? string_field(*attached, "sessionId") : "";
    if (session_.empty()) {
        throw std::runtime_error("cannot attach to the page at " + url);
    }
    if (!preload.empty()) {
        if (!call("Page.enable", "{}", true) || !call("Page.addScriptToEvaluateOnNewDocument", "{\"source\":" + json_string(preload) + "}", true) ||
            !call("Page.navigate", "{\"url\":" + json_string(url) + "}", true)) {
            throw std::runtime_error("cannot open " + url + " with the preloaded script");
        }
    }
}

std::optional<std::string> CdpBrowser::eval(const std::string& js) {
    // The page turns the value into JSON itself, so the answer is always one string to unescape.
    const std::string expr = "(async () => JSON.stringify(await (async () => (" + js + "))()))()";
    const auto reply = call("Runtime.evaluate",
                            "{\"expression\":" + json_string(expr) + ",\"returnByValue\":true,\"awaitPromise\":true}", true);
    if (!reply || reply->find("\"exceptionDetails\"") != std::string::npos) {
        return std::nullopt;
    }
    const auto v = reply->find("\"value\":\"");
    if (v == std::string::npos) {
        return std::nullopt;  // undefined
    }
    return read_json_string(*reply, v + 8);
}

bool CdpBrowser::wait_true(const std::string& js, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    do {
        if (eval("!!(" + js + ")") == "true") {
            return true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    } while (std::chrono::steady_clock::now() < deadline);
    return false;
}

bool CdpBrowser::click(const std::string& selector, std::chrono::milliseconds hold) {
    const auto where = eval("(() => { const e = document.querySelector(" + json_string(selector) +
                            "); if (!e) return null; e.scrollIntoView({block: 'center'}); const r = e.getBoundingClientRect();"
                            " return Math.round(r.x + r.width / 2) + ' ' + Math.round(r.y + r.height / 2); })()");
    if (!where || where->empty() || where->front() != '"') {
        return false;
    }
    int x = 0, y = 0;
    if (std::sscanf(where->c_str(), "\"%d %d\"", &x, &y) != 2) {
        return false;
    }
    for (const char* type : {"mousePressed", "mouseReleased"}) {
        if (!call("Input.dispatchMouseEvent",
                  "{\"type\":\"" + std::string(type) + "\",\"x\":" + std::to_string(x) + ",\"y\":" + std::to_string(y) +
                      ",\"button\":\"left\",\"buttons\":1,\"clickCount\":1}",
                  true)) {
            return false;
        }
        if (hold.count() > 0 && std::string(type) == "mousePressed") {
            std::this_thread::sleep_for(hold);
        }
    }
    return true;
}

bool CdpBrowser::type_key(const std::string& key) {
    for (const char* type : {"keyDown", "keyUp"}) {
        std::string params = "{\"type\":\"" + std::string(type) + "\",\"key\":" + json_string(key);
        if (std::string(type) == "keyDown" && key.size() == 1) {
            params += ",\"text\":" + json_string(key);
        }
        if (!call("Input.dispatchKeyEvent", params + "}", true)) {
            return false;
        }
    }
    return true;
}

bool CdpBrowser::set_viewport(int width, int height) {
    return call("Emulation.setDeviceMetricsOverride",
                "{\"width\":" + std::to_string(width) + ",\"height\":" + std::to_string(height) +
                    ",\"deviceScaleFactor\":1,\"mobile\":false}",
                true)
        .has_value();
}

void CdpBrowser::close_page() {
    if (!target_.empty()) {
        call("Target.closeTarget", "{\"targetId\":\"" + target_ + "\"}", false);
        target_.clear();
        session_.clear();
    }
}

}  // namespace tritonz::browser
