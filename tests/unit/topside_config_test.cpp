// The topside's settings file (issue 29): where it is looked for, what it may hold, and its place
// below the environment (the options' place above both is checked by unit_cli_usage).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tritonz/common/config.hpp"
#include "topside_config.hpp"

namespace tritonz::cli {
namespace {

namespace fs = std::filesystem;

class TopsideConfigTest : public ::testing::Test {
protected:
    TopsideConfigTest() {
        char pattern[] = "/tmp/topside_config_test.XXXXXX";
        dir_ = mkdtemp(pattern);
        for (const char* v : {"TRITONZ_TOPSIDE_CONFIG", "XDG_CONFIG_HOME", "TRITONZ_DOMAIN", "TRITONZ_VEHICLE", "TRITONZ_PROFILE",
                              "FASTDDS_DEFAULT_PROFILES_FILE", "TRITONZ_KEYS", "TRITONZ_NODE", "TRITONZ_PEERS", "TRITONZ_ADDRESSES"}) {
            if (const char* was = std::getenv(v)) {
                saved_.emplace_back(v, was);
            }
            unsetenv(v);
        }
        setenv("HOME", dir_.c_str(), 1);
    }
    ~TopsideConfigTest() override {
        for (const auto& [k, v] : saved_) {
            setenv(k.c_str(), v.c_str(), 1);
        }
        fs::remove_all(dir_);
    }
    fs::path write(const fs::path& rel, const std::string& text) {
        const fs::path p = dir_ / rel;
        fs::create_directories(p.parent_path());
        std::ofstream(p) << text;
        return p;
    }
    fs::path dir_;
    std::vector<std::pair<std::string, std::string>> saved_;
};

TEST_F(TopsideConfigTest, EverySettingIsReadWithRelativePathsFromTheFilesFolder) {
    fs::create_directories(dir_ / ".config/tritonz/keys");
    write(".config/tritonz/my.xml", "<dds/>\n");
    const auto file = write(".config/tritonz/topside.yaml",
                            "vehicle: rov2\ndomain: 7\nprofile: my.xml\npeers: 192.168.2.2, 192.168.2.3\n"
                            "addresses: 192.168.2.1\nkeys: keys\nnode: topside\n");
    const TopsideConfig t = TopsideConfig::find();
    EXPECT_EQ(t.origin, file.string());
    EXPECT_EQ(t.options.vehicle, "rov2");
    EXPECT_EQ(t.options.domain, 7);
    EXPECT_EQ(t.options.profiles_file, (dir_ / ".config/tritonz/my.xml").string());
    EXPECT_EQ(t.options.peers, (std::vector<std::string>{"192.168.2.2", "192.168.2.3"}));
    EXPECT_EQ(t.options.addresses, (std::vector<std::string>{"192.168.2.1"}));
    EXPECT_EQ(t.options.keys_dir, (dir_ / ".config/tritonz/keys").string());
    EXPECT_EQ(t.options.node, "topside");
}

TEST_F(TopsideConfigTest, AShippedProfileIsTakenByNameAndAMissingFileIsAnError) {
    write(".config/tritonz/topside.yaml", "profile: tether\n");
    EXPECT_EQ(TopsideConfig::find().options.profiles_file, "tether");
    write(".config/tritonz/topside.yaml", "profile: gone.xml\n");
    EXPECT_THROW(TopsideConfig::find(), ConfigError);
}

TEST_F(TopsideConfigTest, TheSearchOrderIsTheNamedFileThenXdgThenHome) {
    EXPECT_TRUE(TopsideConfig::find().origin.empty() || TopsideConfig::find().origin == "/etc/tritonz/topside.yaml");
    write(".config/tritonz/topside.yaml", "vehicle: home\n");
    EXPECT_EQ(TopsideConfig::find().options.vehicle, "home");
    write("xdg/tritonz/topside.yaml", "vehicle: xdg\n");
    setenv("XDG_CONFIG_HOME", (dir_ / "xdg").c_str(), 1);
    EXPECT_EQ(TopsideConfig::find().options.vehicle, "xdg");
    const auto named = write("elsewhere.yaml", "vehicle: named\n");
    setenv("TRITONZ_TOPSIDE_CONFIG", named.c_str(), 1);
    EXPECT_EQ(TopsideConfig::find().options.vehicle, "named");
    setenv("TRITONZ_TOPSIDE_CONFIG", (dir_ / "missing.yaml").c_str(), 1);
    EXPECT_THROW(TopsideConfig::find(), ConfigError);  // named on purpose: its absence is an error
}

TEST_F(TopsideConfigTest, ABrokenFileIsAnErrorNamingItsLine) {
    const auto expect_error = [this](const std::string& text, const std::string& says) {
        const auto f = write("t.yaml", text);
        try {
            TopsideConfig::load(f.string());
            ADD_FAILURE() << "no error for: " << text;
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
    };
    expect_error("vehicel: rov2\n", "t.yaml:1: vehicel: unknown key");
    expect_error("vehicle: rov2\ndomain: 300\n", "t.yaml:2: domain: must be between 0 and 232");
    expect_error("keys: nowhere\n", "keys: '" + (dir_ / "nowhere").string() + "' is not a directory");
    expect_error("vehicle: ''\n", "vehicle: must not be empty");
}

TEST_F(TopsideConfigTest, TheEnvironmentOverridesTheFileAndEachSourceIsNamed) {
    const auto file = write(".config/tritonz/topside.yaml", "vehicle: rov2\ndomain: 7\npeers: 10.0.0.2\n");
    setenv("TRITONZ_DOMAIN", "9", 1);
    setenv("TRITONZ_PEERS", "", 1);  // set empty: no peers, over the file's
    SettingSources sources;
    const DdsOptions o = topside_options(TopsideConfig::find(), sources);
    EXPECT_EQ(o.vehicle, "rov2");
    EXPECT_EQ(o.domain, 9);
    EXPECT_TRUE(o.peers.empty());
    EXPECT_EQ(sources.of("vehicle"), file.string());
    EXPECT_EQ(sources.of("domain"), "environment TRITONZ_DOMAIN");
    EXPECT_EQ(sources.of("peers"), "environment TRITONZ_PEERS");
    EXPECT_EQ(sources.of("keys"), "default");
    const std::string shown = render_settings(o, sources, file.string());
    EXPECT_NE(shown.find("topside file: " + file.string() + "\n"), std::string::npos) << shown;
    EXPECT_NE(shown.find("vehicle    rov2"), std::string::npos) << shown;
    EXPECT_NE(shown.find("keys       (none: DDS Security off)"), std::string::npos) << shown;
}

TEST_F(TopsideConfigTest, NoFileLeavesTheDefaults) {
    SettingSources sources;
    TopsideConfig none;
    const DdsOptions o = topside_options(none, sources);
    EXPECT_EQ(o.vehicle, DdsOptions{}.vehicle);
    EXPECT_EQ(o.domain, 0);
    EXPECT_EQ(sources.of("vehicle"), "default");
}

}  // namespace
}  // namespace tritonz::cli
