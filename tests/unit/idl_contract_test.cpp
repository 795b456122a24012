// The IDL is the contract; message_fields.hpp restates it for the codec (member order, ranges,
// sequence bounds, enumerator names). This test reads idl/*.idl and fails on any difference, so
// the restatement cannot drift. String bounds are checked against the generated fixed_string<N>.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "tritonz/runtime/message_codec.hpp"

namespace tritonz {
namespace {

// Every struct and enum of the IDL, by name. A struct added to the IDL but not here fails the
// first test; once here, it needs a visit_fields to compile.
#define TRITONZ_IDL_STRUCTS(X)                                                                                   \
    X(Header) X(PilotCommand) X(ArmRequest) X(ThrusterOutput) X(ThrusterOutputs) X(SafetyEvent) X(RequestAnswer)                  \
    X(PropulsionStatus) X(GripperCommand) X(GripperState) X(Environment) X(Battery) X(Leak) X(Depth) X(Attitude) X(VehicleState)      \
    X(SimControl) X(SimSensors) X(SimNavigation) X(VideoFrame) X(Detection) X(Detections) X(VideoFeedback) X(VideoSetting) X(LinkStatus) \
    X(Health)
#define TRITONZ_IDL_ENUMS(X) \
    X(PilotSource) X(VehicleMode) X(ArmAction) X(FailsafeReason) X(Dof) X(GripperAction) X(SimLeak) X(VideoEncoding) X(HealthState)

struct IdlMember {
    std::string name;
    std::string type;
    std::optional<std::size_t> bound;          // string<N>, sequence<T, N>
    std::optional<std::pair<double, double>> range;  // "// [min, max]" leading its comment
};

struct Idl {
    std::map<std::string, std::vector<IdlMember>> structs;
    std::map<std::string, std::vector<std::string>> enums;
};

double idl_number(const std::string& text) {
    if (text == "pi") return M_PI;
    if (text == "-pi") return -M_PI;
    return std::stod(text);
}

Idl read_idl(const std::string& dir) {
    Idl idl;
    const std::regex open_struct(R"(^\s*struct\s+(\w+)\s*\{)");
    const std::regex open_enum(R"(^\s*enum\s+(\w+)\s*\{)");
    const std::regex member(R"(^\s*(@key\s+)?([\w:]+(?:<[^>]*>)?)\s+(\w+)\s*;\s*(?://\s*(.*))?$)");
    const std::regex string_bound(R"(^string<(\d+)>$)");
    const std::regex sequence_bound(R"(^sequence<[\w:]+,\s*(\d+)>$)");
    const std::regex range(R"(^\[\s*(-?[\d.]+|-?pi)\s*,\s*(-?[\d.]+|-?pi)\s*\])");
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".idl") {
            continue;
        }
        std::ifstream in(entry.path());
        std::string line;
        std::string current_struct;
        std::string current_enum;
        while (std::getline(in, line)) {
            std::smatch m;
            if (!current_enum.empty()) {
                std::string body = line.substr(0, line.find("//"));
                if (body.find('}') != std::string::npos) {
                    current_enum.clear();
                    continue;
                }
                std::stringstream items(body);
                std::string item;
                while (std::getline(items, item, ',')) {
                    item.erase(0, item.find_first_not_of(" \t"));
                    item.erase(item.find_last_not_of(" \t") + 1);
                    if (!item.empty()) {
                        idl.enums[current_enum].push_back(item);
                    }
                }
            } else if (!current_struct.empty()) {
                if (line.find("};") != std::string::npos && line.find("//") > line.find("};")) {
                    current_struct.clear();
                } else if (std::regex_match(line, m, member)) {
                    IdlMember mm{m[3], m[2], std::nullopt, std::nullopt};
                    std::smatch b;
                    if (std::regex_match(mm.type, b, string_bound) || std::regex_match(mm.type, b, sequence_bound)) {
                        mm.bound = std::stoul(b[1]);
                    }
                    const std::string comment = m[4];
                    std::smatch r;
                    if (std::regex_search(comment, r, range)) {
                        mm.range = std::pair{idl_number(r[1]), idl_number(r[2])};
                    }
                    idl.structs[current_struct].push_back(mm);
                }
            } else if (std::regex_search(line, m, open_struct)) {
                current_struct = m[1];
                idl.structs[current_struct];
            } else if (std::regex_search(line, m, open_enum)) {
                current_enum = m[1];
                idl.enums[current_enum];
            }
        }
    }
    return idl;
}

const Idl& idl() {
    static const Idl parsed = read_idl(std::string(TRITONZ_SOURCE_DIR) + "/idl");
    return parsed;
}

struct CodecField {
    std::string name;
    std::optional<std::size_t> bound;
    std::optional<std::pair<double, double>> range;
};

struct Describe {
    std::vector<CodecField> fields;
    template <class F> void operator()(std::string_view name, F& m) { add(name, m, std::nullopt); }
    template <class F> void operator()(std::string_view name, F& m, Range r) { add(name, m, r); }
    template <class F> void add(std::string_view name, F&, std::optional<Range> r) {
        CodecField f{std::string(name), std::nullopt, std::nullopt};
        if constexpr (codec_detail::is_fixed_string<F>::value) {
            f.bound = codec_detail::text_bound<F>::value;
            EXPECT_FALSE(r.has_value()) << name << ": a string's bound is in its type, not restated";
        } else if constexpr (codec_detail::is_vector<F>::value) {
            if (r) {
                f.bound = static_cast<std::size_t>(r->max);
            }
        } else if (r) {
            f.range = std::pair{r->min, r->max};
        }
        fields.push_back(f);
    }
};

template <class T> std::vector<CodecField> codec_fields() {
    T sample;
    Describe d;
    msg::visit_fields(d, sample);
    return d.fields;
}

TEST(IdlContract, EveryIdlStructAndEnumIsCovered) {
    std::set<std::string> structs;
    std::set<std::string> enums;
#define TRITONZ_NAME(T) structs.insert(#T);
    TRITONZ_IDL_STRUCTS(TRITONZ_NAME)
#undef TRITONZ_NAME
#define TRITONZ_NAME(T) enums.insert(#T);
    TRITONZ_IDL_ENUMS(TRITONZ_NAME)
#undef TRITONZ_NAME
    std::set<std::string> idl_structs;
    std::set<std::string> idl_enums;
    for (const auto& [name, members] : idl().structs) {
        idl_structs.insert(name);
    }
    for (const auto& [name, items] : idl().enums) {
        idl_enums.insert(name);
    }
    EXPECT_EQ(idl_structs, structs);
    EXPECT_EQ(idl_enums, enums);
}

template <class T> void expect_struct_matches(const std::string& name) {
    SCOPED_TRACE(name);
    const auto it = idl().structs.find(name);
    ASSERT_NE(it, idl().structs.end());
    const auto& members = it->second;
    const auto fields = codec_fields<T>();
    ASSERT_EQ(fields.size(), members.size()) << "member count differs from the IDL";
    for (std::size_t i = 0; i < fields.size(); ++i) {
        const auto& f = fields[i];
        const auto& m = members[i];
        EXPECT_EQ(f.name, m.name) << "member " << i;
        EXPECT_EQ(f.bound, m.bound) << m.name << " (" << m.type << "): bound";
        ASSERT_EQ(f.range.has_value(), m.range.has_value()) << m.name << ": a [min, max] in one place only";
        if (f.range) {
            EXPECT_NEAR(f.range->first, m.range->first, 1e-6) << m.name;
            EXPECT_NEAR(f.range->second, m.range->second, 1e-6) << m.name;
        }
    }
}

TEST(IdlContract, MembersRangesAndBoundsMatchTheCodec) {
#define TRITONZ_CHECK(T) expect_struct_matches<msg::T>(#T);
    TRITONZ_IDL_STRUCTS(TRITONZ_CHECK)
#undef TRITONZ_CHECK
}

template <class E> void expect_enum_matches(const std::string& name) {
    SCOPED_TRACE(name);
    const auto it = idl().enums.find(name);
    ASSERT_NE(it, idl().enums.end());
    const auto names = msg::enum_names(E{});
    EXPECT_EQ(std::vector<std::string>(names.begin(), names.end()), it->second);
}

TEST(IdlContract, EnumeratorNamesMatchTheCodec) {
#define TRITONZ_CHECK(E) expect_enum_matches<msg::E>(#E);
    TRITONZ_IDL_ENUMS(TRITONZ_CHECK)
#undef TRITONZ_CHECK
}

TEST(IdlContract, TheParserSeesWhatItChecks) {
    // Guards against a parser that finds nothing and so passes everything.
    const auto& pilot = idl().structs.at("PilotCommand");
    ASSERT_EQ(pilot.size(), 7u);
    EXPECT_EQ(pilot[1].name, "surge");
    EXPECT_EQ(pilot[1].range, (std::pair{-1.0, 1.0}));
    EXPECT_EQ(idl().structs.at("Health")[0].bound, 32u);
    EXPECT_EQ(idl().structs.at("ThrusterOutputs")[2].bound, 12u);
    EXPECT_EQ(idl().enums.at("Dof"), (std::vector<std::string>{"DOF_SURGE", "DOF_SWAY", "DOF_HEAVE", "DOF_YAW"}));
}

}  // namespace
}  // namespace tritonz
