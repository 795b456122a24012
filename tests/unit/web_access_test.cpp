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

TEST(WebAccess, ABearerTokenOrASessionTheSignInStarted) {
    WebAccess a(kToken, false);
    EXPECT_TRUE(a.presents_token("", "Bearer " + kToken));
    EXPECT_TRUE(a.presents_token("", "bearer " + kToken));  // the scheme is case-insensitive
    EXPECT_FALSE(a.presents_token("", ""));
    EXPECT_FALSE(a.presents_token("", "Bearer " + kToken.substr(1)));  // one character short
    EXPECT_FALSE(a.presents_token("", "Bearer " + kToken + "x"));      // one too many
    EXPECT_FALSE(a.presents_token("", "Basic " + kToken));
    EXPECT_FALSE(a.presents_token("", "Bearer "));
    // The token itself is no cookie: only a session the sign-in started is.
    EXPECT_FALSE(a.presents_token("tritonz_pilot=" + kToken, ""));
    const std::string cookie = a.start_session(false);
    const std::string id = cookie.substr(std::string("tritonz_pilot=").size(), cookie.find(';') - std::string("tritonz_pilot=").size());
    EXPECT_EQ(id.size(), 48u);
    EXPECT_EQ(id.find(kToken), std::string::npos);
    EXPECT_TRUE(a.presents_token("tritonz_pilot=" + id, ""));
    EXPECT_TRUE(a.presents_token("theme=dark; tritonz_pilot=" + id + "; lang=en", ""));
    EXPECT_FALSE(a.presents_token("other_pilot=" + id, ""));
    EXPECT_FALSE(a.presents_token("tritonz_pilot=" + id.substr(1), ""));
    EXPECT_TRUE(a.matches(kToken));
    EXPECT_FALSE(a.matches(""));
    // Another server (a restart) knows none of this one's sessions.
    WebAccess restarted(kToken, false);
    EXPECT_FALSE(restarted.presents_token("tritonz_pilot=" + id, ""));
}

TEST(WebAccess, TheNewestSessionsAreKept) {
    WebAccess a(kToken, false);
    const auto id_of = [](const std::string& c) { return c.substr(14, c.find(';') - 14); };
    const std::string first = id_of(a.start_session(false));
    std::string last;
    for (std::size_t i = 0; i < WebAccess::kMaxSessions; ++i) {
        last = id_of(a.start_session(false));
    }
    EXPECT_FALSE(a.presents_token("tritonz_pilot=" + first, ""));  // the oldest is forgotten
    EXPECT_TRUE(a.presents_token("tritonz_pilot=" + last, ""));
}

TEST(WebAccess, TheSessionCookieIsHttpOnlySameSiteAndSecureOverHttps) {
    WebAccess a(kToken, false);
    const std::string c = a.start_session(false);
    EXPECT_EQ(c.rfind("tritonz_pilot=", 0), 0u) << c;
    EXPECT_NE(c.find("; Path=/; HttpOnly; SameSite=Strict"), std::string::npos) << c;
    EXPECT_EQ(c.find("Secure"), std::string::npos) << c;
    EXPECT_NE(a.start_session(true).find("; Secure"), std::string::npos);
}

TEST(WebAccess, APostFromAnotherSitesPageIsNotSameOrigin) {
    EXPECT_TRUE(same_origin("", "192.168.2.2:8080", false));  // curl, a script
    EXPECT_TRUE(same_origin("http://192.168.2.2:8080", "192.168.2.2:8080", false));
    EXPECT_TRUE(same_origin("https://rov.local:8443", "rov.local:8443", true));
    EXPECT_FALSE(same_origin("http://evil.example", "192.168.2.2:8080", false));
    EXPECT_FALSE(same_origin("http://192.168.2.2:8081", "192.168.2.2:8080", false));  // another port's page
    EXPECT_FALSE(same_origin("http://192.168.2.2:8080", "192.168.2.2:8080", true));   // plain page, HTTPS server
    EXPECT_FALSE(same_origin("null", "192.168.2.2:8080", false));                     // a sandboxed frame
}

TEST(WebAccess, ALoggedPathCannotForgeALine) {
    EXPECT_EQ(loggable("/api/arm"), "/api/arm");
    EXPECT_EQ(loggable("/x\ntritonz web: fake"), "/x\\x0atritonz web: fake");
    EXPECT_EQ(loggable("a\"b"), "a\\x22b");
    EXPECT_EQ(loggable(std::string(300, 'a')).size(), 203u);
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

TEST_F(TokenFile, OneLineTrimmed) {
    EXPECT_EQ(read_pilot_token(write("  " + kToken + " \n")), kToken);
    EXPECT_EQ(read_pilot_token(write(kToken + "\r\n")), kToken);  // written on Windows
    EXPECT_EQ(read_pilot_token(write("q8Vd3+xKf0/LmZ2pA7sT9w==\n")), "q8Vd3+xKf0/LmZ2pA7sT9w==");  // base64
}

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
    EXPECT_NE(message(write("two words are not one token\n")).find("has a ' ': only letters, digits"), std::string::npos);
    // A ';' would end the value in a header; a quote would break the page's form.
    EXPECT_NE(message(write("q8Vd3;xKf0_LmZ2pA7sT9wYb\n")).find("has a ';'"), std::string::npos);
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
    // Another address, or another reason from the same one, is its own account.
    EXPECT_TRUE(log.refuse("10.0.0.3", "POST /api/arm", "no pilot token", t0 + milliseconds(100)));
    EXPECT_TRUE(log.refuse("10.0.0.2", "POST /api/arm", "sent by a page from http://evil.example", t0 + milliseconds(150)));
    const auto later = log.refuse("10.0.0.2", "POST /api/drive", "no pilot token", t0 + milliseconds(1000));
    ASSERT_TRUE(later);
    EXPECT_EQ(*later, "refused POST /api/drive from 10.0.0.2: no pilot token (19 more refused since the last line)");
    EXPECT_FALSE(log.refuse("10.0.0.2", "POST /api/drive", "no pilot token", t0 + milliseconds(1500)));
}

}  // namespace
}  // namespace tritonz::cli
