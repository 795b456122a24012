#include "tritonz/gateway/lcd_layout.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tritonz::gateway {

namespace {
std::string fit(std::string s) {
    s.resize(serial::LcdTextMsg::kColumns, ' ');
    return s;
}
}  // namespace

serial::LcdTextMsg lay_out_lcd(const LcdInputs& in) {
    serial::LcdTextMsg m;
    const std::string t = in.temperature_c ? fmt::format("{:.1f}", std::clamp(*in.temperature_c, -9.9, 99.9)) : "--.-";
    const std::string h = in.humidity_pct ? fmt::format("{:.0f}", std::clamp(*in.humidity_pct, 0.0, 99.0)) : "--";
    const std::string b = in.battery_pct ? fmt::format("{:.0f}", std::clamp(*in.battery_pct, 0.0, 99.0)) : "--";
    m.line1 = fit(fmt::format("T{}C H{}% B{}%", t, h, b));
    std::string state;
    if (in.leak) {
        state = "LEAK!";
    } else if (!in.propulsion_heard) {
        state = "NO PROP";
    } else if (!in.failsafe.empty()) {
        state = "FS " + in.failsafe;
    } else {
        state = in.armed ? "ARMED" : "DISARM";
    }
    state.resize(7, ' ');
    m.line2 = fit(fmt::format("{} {:<3} L{:>3}", state, in.pilot.substr(0, 3), std::clamp(in.link_quality_pct, 0, 100)));
    m.flags = static_cast<std::uint8_t>((in.armed ? 1 : 0) | (in.handheld_in_control ? 2 : 0) | (!in.failsafe.empty() ? 4 : 0));
    return m;
}

}  // namespace tritonz::gateway
