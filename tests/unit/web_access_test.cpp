// Who may drive through `tritonz web` (tools/tritonz/web_access.hpp).
#include "web_access.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tritonz/common/config.hpp"

namespace tritonz::cli {
namespace {

const std::string kToken = "q8Vd3-xKf0_LmZ2pA7sT9wYb";

TEST(WebRoutes, PagesSignInTelemetryAndControls) {
    EXPECT_EQ(classify_web_route("GET", "/"), WebRoute::Page);
    EXPECT_EQ(classify_web_route("GET", "/app.js"), WebRoute::Page);
    EXPECT_EQ(classify_web_route("GET", "/favicon.ico"), WebRoute::Page);
    EXPECT_EQ(classify_web_route("GET", "/api/session"), WebRoute::Session);
    EXPECT_EQ(classify_web_route("POST", "/api/login"), WebRoute::SignIn);
    EXPECT_EQ(classify_web_route("GET", "/video.mjpg"), WebRoute::Telemetry);
    EXPECT_EQ(classify_web_route("GET", "/events"), WebRoute::Telemetry);
    EXPECT_EQ(classify_web_route("GET", "/api/gamepad"), WebRoute::Telemetry);
    EXPECT_EQ(classify_web_route("POST", "/api/arm"), WebRoute::Control);
    EXPECT_EQ(classify_web_route("POST", "/api/drive"), WebRoute::Control);
    // A verb or path it does not know is a control call: closed unless the token is shown.
    EXPECT_EQ(classify_web_route("POST", "/events"), WebRoute::Control);
    EXPECT_EQ(classify_web_route("GET", "/api/login"), WebRoute::Control);
    EXPECT_EQ(classify_web_route("GET", "/etc/passwd"), WebRoute::Control);
}

TEST(WebAccess, NoTokenLeavesEverythingOpen) {
    const WebAccess open("", false);
    EXPECT_FALSE(open.token_needed());
    EXPECT_TRUE(open.allows(WebRoute::Control, false));
    EXPECT_FALSE(open.presents_token("tritonz_pilot=", ""));
    EXPECT_FALSE(open.matches(""));
}

TEST(WebAccess, ControlsNeedTheTokenTelemetryAsConfigured) {
    const WebAccess closed(kToken, false);
    for (const auto r : {WebRoute::Page, WebRoute::Session, WebRoute::SignIn}) {
        EXPECT_TRUE(closed.allows(r, false));
    }
    EXPECT_FALSE(closed.allows(WebRoute::Telemetry, false));
    EXPECT_FALSE(closed.allows(WebRoute::Control, false));
    EXPECT_TRUE(closed.allows(WebRoute::Telemetry, true));
    EXPECT_TRUE(closed.allows(WebRoute::Control, true));

    const WebAccess open_telemetry(kToken, true);
    EXPECT_TRUE(open_telemetry.allows(WebRoute::Telemetry, false));
    EXPECT_FALSE(open_telemetry.allows(WebRoute::Control, false));
}

TEST(WebAccess, TheTokenAsCookieOrBearer) {
    const WebAccess a(kToken, false);
    EXPECT_TRUE(a.presents_token("tritonz_pilot=" + kToken, ""));
    EXPECT_TRUE(a.presents_token("theme=dark; tritonz_pilot=" + kToken + "; lang=en", ""));
    EXPECT_TRUE(a.presents_token("", "Bearer " + kToken));
    EXPECT_FALSE(a.presents_token("", ""));
    EXPECT_FALSE(a.presents_token("tritonz_pilot=" + kToken.substr(1), ""));       // one character short
    EXPECT_FALSE(a.presents_token("tritonz_pilot=" + kToken + "x", ""));            // one too many
    EXPECT_FALSE(a.presents_token("other_pilot=" + kToken, ""));                    // another cookie's value
    EXPECT_FALSE(a.presents_token("", "Basic " + kToken));
    EXPECT_FALSE(a.presents_token("", "Bearer "));
    EXPECT_TRUE(a.matches(kToken));
    EXPECT_FALSE(a.matches(""));
}

TEST(WebAccess, TheSignInCookieIsHttpOnlyAndSameSite) {
    const WebAccess a(kToken, false);
    const std::string c = a.session_cookie();
    EXPECT_EQ(c.rfind("tritonz_pilot=" + kToken + ";", 0), 0u) << c;
    EXPECT_NE(c.find("HttpOnly"), std::string::npos);
    EXPECT_NE(c.find("SameSite=Strict"), std::string::npos);
    EXPECT_NE(c.find("Path=/"), std::string::npos);
}

class TokenFile : public ::testing::Test {
protected:
    std::string write(const std::string& text) {
        std::ofstream(path_) << text;
        return path_;
    }
    void TearDown() override { std::filesystem::remove(path_); }
    std::string path_ = ::testing::TempDir() + "/web.token." + std::to_string(::getpid());
};

TEST_F(TokenFile, OneLineTrimmed) { EXPECT_EQ(read_pilot_token(write("  " + kToken + " \n")), kToken); }

TEST_F(TokenFile, TooShortMissingOrSpacedIsAConfigError) {
    const auto message = [](const std::string& path) {
        try {
            read_pilot_token(path);
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(write("short-token\n")).find("is 11 characters; at least 16"), std::string::npos);
    EXPECT_NE(message(write("two words are not one token\n")).find("a space"), std::string::npos);
    EXPECT_NE(message(write("")).find("is 0 characters"), std::string::npos);
    EXPECT_NE(message("/nonexistent/web.token").find("cannot read the pilot token /nonexistent/web.token"), std::string::npos);
}

TEST(RefusalLog, FirstSaidAtOnceThenOnceASecondWithTheCount) {
    RefusalLog log;
    const auto t0 = std::chrono::steady_clock::time_point{} + std::chrono::hours(1);
    using std::chrono::milliseconds;
    const auto first = log.refuse("10.0.0.2", "POST /api/drive", "no pilot token", t0);
    ASSERT_TRUE(first);
    EXPECT_EQ(*first, "refused POST /api/drive from 10.0.0.2: no pilot token");
    for (int i = 1; i <= 19; ++i) {  // a page posting 20 a second
        EXPECT_FALSE(log.refuse("10.0.0.2", "POST /api/drive", "no pilot token", t0 + milliseconds(50 * i)));
    }
    // Another address is its own account.
    EXPECT_TRUE(log.refuse("10.0.0.3", "POST /api/arm", "no pilot token", t0 + milliseconds(100)));
    const auto later = log.refuse("10.0.0.2", "POST /api/drive", "no pilot token", t0 + milliseconds(1000));
    ASSERT_TRUE(later);
    EXPECT_EQ(*later, "refused POST /api/drive from 10.0.0.2: no pilot token (19 more refused since the last line)");
    EXPECT_FALSE(log.refuse("10.0.0.2", "POST /api/drive", "no pilot token", t0 + milliseconds(1500)));
}

}  // namespace
}  // namespace tritonz::cli
