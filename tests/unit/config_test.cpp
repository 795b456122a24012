#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../test_support.hpp"

#include <cstdio>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "tritonz/common/config.hpp"

namespace tritonz {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) { return testing::error_of<ConfigError>(f); }

TEST(Config, ReadsValuesAndFallbacks) {
    const auto c = ConfigSection::from_string("a: 1.5\nb: {c: 3, d: yes}\nname: rov\n", "t.yaml");
    EXPECT_DOUBLE_EQ(c.number("a", 0, 0, 10), 1.5);
    EXPECT_DOUBLE_EQ(c.number("missing", 7, 0, 10), 7);
    const auto b = c.section("b");
    EXPECT_EQ(b.integer("c", 0, 0, 5), 3);
    EXPECT_TRUE(b.boolean("d", false));
    EXPECT_EQ(c.text("name", ""), "rov");
    EXPECT_NO_THROW(c.reject_unknown_keys());
}

TEST(Config, DuplicateKeysAreRejectedNotSilentlyFirstWins) {
    EXPECT_EQ(error_of([] { ConfigSection::from_string("rate_hz: 50\nrate_hz: 10\n", "p.yaml"); }),
              "p.yaml:2: rate_hz: given twice (first on line 1)");
    EXPECT_EQ(error_of([] { ConfigSection::from_string("control:\n  a: 1\n  b: 2\n  a: 3\n", "p.yaml"); }),
              "p.yaml:4: control.a: given twice (first on line 2)");
    EXPECT_EQ(error_of([] { ConfigSection::from_string("thrusters:\n  - {name: x, name: y}\n", "p.yaml"); }),
              "p.yaml:2: thrusters[0].name: given twice (first on line 2)");
    EXPECT_EQ(error_of([] { ConfigSection::from_string("a: {x: 1}\nb: {x: 1}\n", "p.yaml"); }), "<no error>");
}

TEST(Config, UnknownKeyNamesFileLineAndPath) {
    const auto c = ConfigSection::from_string("a: 1\nphysics:\n  mass_kg: 11\n  mas_kg: 12\n", "veh.yaml");
    c.number("a", 0, 0, 10);
    c.section("physics").number("mass_kg", 0, 0, 100);
    EXPECT_EQ(error_of([&] { c.reject_unknown_keys(); }), "veh.yaml:4: physics.mas_kg: unknown key");
}

TEST(Config, OutOfRangeValueIsRejectedWithItsBounds) {
    const auto c = ConfigSection::from_string("physics:\n  mass_kg: -3\n", "veh.yaml");
    EXPECT_EQ(error_of([&] { c.section("physics").number("mass_kg", 1, 0.1, 100); }),
              "veh.yaml:2: physics.mass_kg: must be between 0.1 and 100, got -3");
}

TEST(Config, NonNumbersAndNonFiniteAreRejected) {
    const auto c = ConfigSection::from_string("a: fast\nb: .nan\nc: [1, 2]\n", "x.yaml");
    EXPECT_THAT(error_of([&] { c.number("a", 0, 0, 1); }), HasSubstr("a: must be a number, got 'fast'"));
    EXPECT_THAT(error_of([&] { c.number("b", 0, -1e9, 1e9); }), HasSubstr("b: must be a finite number"));
    EXPECT_THAT(error_of([&] { c.number("c", 0, 0, 1); }), HasSubstr("c: must be a number"));
}

TEST(Config, RequiredKeyMissing) {
    const auto c = ConfigSection::from_string("physics: {}\n", "v.yaml");
    EXPECT_THAT(error_of([&] { c.section("physics").required_number("mass_kg", 0, 1); }),
                HasSubstr("physics.mass_kg: is required"));
}

TEST(Config, ChoiceListsWhatIsAllowed) {
    const auto c = ConfigSection::from_string("backend: pca9686\n", "p.yaml");
    EXPECT_THAT(error_of([&] { c.choice("backend", "sim", {"sim", "pca9685", "sysfs-pwm"}); }),
                HasSubstr("backend: must be one of sim, pca9685, sysfs-pwm, got 'pca9686'"));
}

TEST(Config, BrokenYamlGivesLine) {
    EXPECT_THAT(error_of([] { ConfigSection::from_string("a: 1\nb: [1, 2\nc: 3\n", "broken.yaml"); }),
                HasSubstr("broken.yaml:"));
    EXPECT_THAT(error_of([] { ConfigSection::from_string("a: 1\nb: [1, 2\nc: 3\n", "broken.yaml"); }),
                HasSubstr("not valid YAML"));
    EXPECT_THAT(error_of([] { ConfigSection::from_string("- 1\n- 2\n", "list.yaml"); }),
                HasSubstr("top level must be a mapping"));
}

TEST(Config, MissingFile) {
    EXPECT_EQ(error_of([] { ConfigSection::load_file("/nonexistent/x.yaml"); }),
              "/nonexistent/x.yaml: cannot open config file");
}

TEST(Config, NamedFileThatIsNotThereNamesItsKeyAndWhereItWasLooked) {
    const std::string dir = ::testing::TempDir() + "tritonz_config_moved." + std::to_string(::getpid());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string config = dir + "/propulsion.yaml";
    std::ofstream(config) << "backend: sim\n";
    const auto root = ConfigSection::load_file(config);
    EXPECT_EQ(error_of([&] { root.file_path("frame_file", "frame.yaml"); }),
              config + ":1: frame_file: cannot open '" + dir +
                  "/frame.yaml' (not set: the default frame.yaml is taken from this config file's folder)");
    std::ofstream(config) << "frame_file: ../frames/mine.yaml\n";
    const auto set = ConfigSection::load_file(config);
    EXPECT_THAT(error_of([&] { set.file_path("frame_file", "frame.yaml"); }),
                HasSubstr(":1: frame_file: cannot open '" + dir +
                          "/../frames/mine.yaml' (a relative path is taken from this config file's folder)"));
    EXPECT_EQ(set.file_path("frame_file", "frame.yaml", ConfigSection::Missing::Allowed), dir + "/../frames/mine.yaml");
    std::ofstream(dir + "/frame.yaml") << "thrusters: []\n";
    EXPECT_EQ(root.file_path("frame_file", "frame.yaml"), dir + "/frame.yaml");
}

TEST(Config, ListItemsTrackUnknownKeys) {
    const auto c = ConfigSection::from_string("items:\n  - {name: a, v: 1}\n  - {name: b, w: 2}\n", "l.yaml");
    for (const auto& item : c.list("items")) {
        item.text("name", "");
        item.number("v", 0, 0, 10);
    }
    EXPECT_EQ(error_of([&] { c.reject_unknown_keys(); }), "l.yaml:3: items[1].w: unknown key");
}

TEST(Config, NumbersListNeedsExactCount) {
    const auto c = ConfigSection::from_string("p: [1, 2]\n", "n.yaml");
    EXPECT_THAT(error_of([&] { c.numbers("p", 3, -1, 1); }), HasSubstr("p: must be a list of 3 numbers"));
}

}  // namespace
}  // namespace tritonz

namespace tritonz {
namespace {

TEST(Config, FilePathsAreRelativeToTheConfigsFolder) {
    const auto c = ConfigSection::from_string("a: frame.yaml\nb: /etc/x.yaml\nc: sub/s.yaml\n", "/opt/rov/cfg/p.yaml");
    constexpr auto kAllowed = ConfigSection::Missing::Allowed;  // none of these exist here
    EXPECT_EQ(c.file_path("a", "", kAllowed), "/opt/rov/cfg/frame.yaml");
    EXPECT_EQ(c.file_path("b", "", kAllowed), "/etc/x.yaml");
    EXPECT_EQ(c.file_path("c", "", kAllowed), "/opt/rov/cfg/sub/s.yaml");
    EXPECT_EQ(c.file_path("missing", ""), "");
    EXPECT_EQ(c.file_path("missing", "d.yaml", kAllowed), "/opt/rov/cfg/d.yaml");
}

}  // namespace
}  // namespace tritonz
