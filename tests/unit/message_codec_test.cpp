#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../test_support.hpp"

#include <cmath>

#include "tritonz/runtime/message_codec.hpp"

namespace tritonz {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) { return testing::error_of<ValueError>(f); }

TEST(MessageCodec, PilotCommandAsTextAndJson) {
    msg::PilotCommand c;
    c.surge(0.5f);
    c.yaw(-0.25f);
    c.gain(1.0f);
    c.source(msg::PILOT_SOURCE_TOPSIDE);
    c.hdr().seq(7);
    const auto text = to_text(c);
    EXPECT_THAT(text, HasSubstr("hdr.seq: 7\n"));
    EXPECT_THAT(text, HasSubstr("surge: 0.5\n"));
    EXPECT_THAT(text, HasSubstr("source: PILOT_SOURCE_TOPSIDE\n"));
    EXPECT_EQ(to_json(c),
              R"({"hdr":{"stamp_ns":0,"seq":7},"surge":0.5,"sway":0,"heave":0,"yaw":-0.25,"gain":1,"source":"PILOT_SOURCE_TOPSIDE"})");
}

TEST(MessageCodec, YamlSetsFieldsEnumsBySuffixAndNestedLists) {
    msg::ThrusterOutputs o;
    apply_yaml("{armed: true, thrusters: [{name: h_port, effort: 0.5, pwm_us: 1700}, {name: h_stbd, effort: -1}]}", o,
               "ThrusterOutputs");
    EXPECT_TRUE(o.armed());
    ASSERT_EQ(o.thrusters().size(), 2u);
    EXPECT_EQ(o.thrusters()[0].name().to_string(), "h_port");
    EXPECT_FLOAT_EQ(o.thrusters()[0].effort(), 0.5f);
    EXPECT_EQ(o.thrusters()[0].pwm_us(), 1700);
    EXPECT_FLOAT_EQ(o.thrusters()[1].effort(), -1.0f);

    msg::PilotCommand c;
    apply_yaml("{source: handheld, surge: 1}", c, "PilotCommand");
    EXPECT_EQ(c.source(), msg::PILOT_SOURCE_HANDHELD);
    apply_yaml("{source: PILOT_SOURCE_WEB}", c, "PilotCommand");
    EXPECT_EQ(c.source(), msg::PILOT_SOURCE_WEB);
    EXPECT_FLOAT_EQ(c.surge(), 1.0f);  // untouched fields keep their values
}

TEST(MessageCodec, OutOfRangeAndNanAreRefusedUnlessUnchecked) {
    msg::PilotCommand c;
    EXPECT_EQ(error_of([&] { apply_yaml("{surge: 1.5}", c, "PilotCommand"); }), "surge: 1.5 is out of range [-1, 1]");
    EXPECT_THAT(error_of([&] { apply_yaml("{heave: .nan}", c, "PilotCommand"); }), HasSubstr("out of range"));
    EXPECT_EQ(c.surge(), 0.0f);
    apply_yaml("{surge: 1.5, heave: .nan}", c, "PilotCommand", /*check_ranges=*/false);
    EXPECT_FLOAT_EQ(c.surge(), 1.5f);
    EXPECT_TRUE(std::isnan(c.heave()));
}

TEST(MessageCodec, UnknownFieldsAndBadValuesAreNamed) {
    msg::PilotCommand c;
    EXPECT_THAT(error_of([&] { apply_yaml("{surg: 0.5}", c, "tritonz::msg::PilotCommand"); }),
                HasSubstr("surg: tritonz::msg::PilotCommand has no such field (fields: hdr, surge, sway"));
    EXPECT_EQ(error_of([&] { apply_yaml("{surge: fast}", c, "PilotCommand"); }), "surge: 'fast' is not a number");
    EXPECT_THAT(error_of([&] { apply_yaml("{source: SUBMARINE}", c, "PilotCommand"); }),
                HasSubstr("source: 'SUBMARINE' is not one of PILOT_SOURCE_NONE"));
    EXPECT_THAT(error_of([&] { apply_yaml("{hdr: {seq: -1}}", c, "PilotCommand"); }),
                HasSubstr("hdr.seq: '-1' does not fit a unsigned 32-bit integer"));
    EXPECT_THAT(error_of([&] { apply_yaml("[1, 2]", c, "PilotCommand"); }), HasSubstr("must be a mapping"));
    EXPECT_THAT(error_of([&] { apply_yaml("{surge: [1}", c, "PilotCommand"); }), HasSubstr("not valid YAML"));
    EXPECT_EQ(error_of([&] { apply_yaml("{surge: 0.1, surge: 0.9}", c, "PilotCommand"); }), "surge: given twice");
}

TEST(MessageCodec, BoundsOnStringsAndSequences) {
    msg::ThrusterOutputs o;
    EXPECT_THAT(error_of([&] { apply_yaml("{thrusters: [{name: a_name_much_too_long_for_it}]}", o, "T"); }),
                HasSubstr("thrusters[0].name: text is longer than its bound of 16"));
    std::string many = "{thrusters: [";
    for (int i = 0; i < 13; ++i) {
        many += "{name: t},";
    }
    many += "]}";
    EXPECT_THAT(error_of([&] { apply_yaml(many, o, "T"); }), HasSubstr("more than 12 items"));
}

TEST(MessageCodec, KeyedStringAndBytes) {
    msg::Health h;
    apply_yaml("{service: propulsion, state: degraded}", h, "Health");
    EXPECT_EQ(h.service().to_string(), "propulsion");
    EXPECT_THAT(to_text(h), HasSubstr("state: HEALTH_DEGRADED"));
    msg::VideoFrame f;
    apply_yaml("{data: [1, 2, 255]}", f, "VideoFrame");
    EXPECT_EQ(f.data(), (std::vector<std::uint8_t>{1, 2, 255}));
    EXPECT_THAT(to_text(f), HasSubstr("data: <3 bytes>"));
    EXPECT_THAT(to_json(f), HasSubstr(R"("data":{"bytes":3})"));
}

TEST(MessageCodec, NonFiniteIsNullInJson) {
    msg::VehicleState s;
    s.north_m(std::nan(""));
    EXPECT_THAT(to_json(s), HasSubstr(R"("north_m":null)"));
}

}  // namespace
}  // namespace tritonz

namespace tritonz {
namespace {

TEST(MessageFields, EnumShortNamesDropTheTypePrefix) {
    EXPECT_EQ(msg::enum_short_name(msg::PILOT_SOURCE_TOPSIDE), "TOPSIDE");
    EXPECT_EQ(msg::enum_short_name(msg::FAILSAFE_OVER_TEMPERATURE), "OVER_TEMPERATURE");
    EXPECT_EQ(msg::enum_short_name(msg::HEALTH_STOPPING), "STOPPING");
    EXPECT_EQ(msg::enum_short_name(msg::DOF_SWAY), "SWAY");
    EXPECT_EQ(msg::enum_short_name(static_cast<msg::Dof>(9)), "9");
}

}  // namespace
}  // namespace tritonz
