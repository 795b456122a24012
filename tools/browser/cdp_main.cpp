// tritonz-cdp: a headless Chromium a test script drives one line at a time on stdin, with one
// answer line on stdout for each (for tests/system/web_test.sh; not installed):
//   preload JS (run before the page's own scripts at the next open) | open URL | eval JS |
//   wait SECONDS JS | click SELECTOR | hold SECONDS SELECTOR | key KEY | viewport WIDTH HEIGHT |
//   close | quit
// Answers: "ok", "ok <json value>", "timeout", "error <why>".
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "cdp_browser.hpp"

int main(int argc, char** argv) {
    const std::string profile = argc > 1 ? argv[1] : "/tmp/tritonz-cdp-profile";
    std::filesystem::create_directories(profile);
    try {
        tritonz::browser::CdpBrowser browser(profile);
        std::cout << "ok ready" << std::endl;
        std::string line, preload;
        while (std::getline(std::cin, line)) {
            const auto sp = line.find(' ');
            const std::string verb = line.substr(0, sp);
            const std::string rest = sp == std::string::npos ? "" : line.substr(sp + 1);
            try {
                if (verb == "preload") {
                    preload = rest;
                    std::cout << "ok" << std::endl;
                } else if (verb == "open") {
                    browser.open(rest, preload);
                    preload.clear();
                    std::cout << "ok" << std::endl;
                } else if (verb == "eval") {
                    const auto v = browser.eval(rest);
                    std::cout << (v ? "ok " + *v : "error the expression threw or gave nothing") << std::endl;
                } else if (verb == "wait") {
                    const auto sp2 = rest.find(' ');
                    const double s = std::atof(rest.substr(0, sp2).c_str());
                    const bool ok = browser.wait_true(rest.substr(sp2 + 1), std::chrono::milliseconds(static_cast<long>(s * 1000)));
                    std::cout << (ok ? "ok" : "timeout") << std::endl;
                } else if (verb == "click") {
                    std::cout << (browser.click(rest) ? "ok" : "error no such element: " + rest) << std::endl;
                } else if (verb == "hold") {
                    const auto sp2 = rest.find(' ');
                    const auto ms = std::chrono::milliseconds(static_cast<long>(std::atof(rest.substr(0, sp2).c_str()) * 1000));
                    const std::string sel = rest.substr(sp2 + 1);
                    std::cout << (browser.click(sel, ms) ? "ok" : "error no such element: " + sel) << std::endl;
                } else if (verb == "key") {
                    std::cout << (browser.type_key(rest) ? "ok" : "error the key was not delivered") << std::endl;
                } else if (verb == "viewport") {
                    int w = 0, h = 0;
                    const bool ok = std::sscanf(rest.c_str(), "%d %d", &w, &h) == 2 && browser.set_viewport(w, h);
                    std::cout << (ok ? "ok" : "error viewport takes WIDTH HEIGHT") << std::endl;
                } else if (verb == "close") {
                    browser.close_page();
                    std::cout << "ok" << std::endl;
                } else if (verb == "quit") {
                    std::cout << "ok" << std::endl;
                    break;
                } else {
                    std::cout << "error unknown verb " << verb << std::endl;
                }
            } catch (const std::exception& e) {
                std::cout << "error " << e.what() << std::endl;
            }
        }
    } catch (const std::exception& e) {
        std::cout << "error " << e.what() << std::endl;
        return 1;
    }
    return 0;
}
