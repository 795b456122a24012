#include "tritonz/gateway/lcd_layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tritonz::gateway {

namespace {
constexpr std::size_t kColumns = serial::LcdTextMsg::kColumns;

std::string fit(std::string s) {
    s.resize(kColumns, ' ');
    return s;
}

// Two columns, right-aligned, "--" when missing: the DHT11 reads whole degrees and percent.
std::string two_digits(std::optional<double> v, double lo) {
    return v ? fmt::format("{:>2.0f}", std::clamp(std::round(*v), lo, 99.0) + 0.0) : "--";  // + 0.0: no "-0"
}

// Word-wrapped over the two lines; a word longer than a line is cut.
std::pair<std::string, std::string> wrap(const std::string& text) {
    std::array<std::string, 2> lines;
    std::size_t line = 0;
    std::istringstream words(text);
    for (std::string w; line < 2 && words >> w;) {
        w.resize(std::min(w.size(), kColumns));
        const std::size_t need = lines[line].empty() ? w.size() : lines[line].size() + 1 + w.size();
        if (need > kColumns && ++line == 2) {
            break;
        }
        lines[line] += (lines[line].empty() ? "" : " ") + w;
    }
    return {fit(lines[0]), fit(lines[1])};
}
}  // namespace

serial::LcdTextMsg lay_out_lcd(const LcdInputs& in) {
    serial::LcdTextMsg m;
    m.flags = static_cast<std::uint8_t>((in.armed ? kLcdArmed : 0) | (in.handheld_in_control ? kLcdHandheldInControl : 0) |
                                        (!in.failsafe.empty() ? kLcdFailsafe : 0));
    if (!in.notice.empty()) {
        std::tie(m.line1, m.line2) = wrap(in.notice);
        m.flags |= kLcdNotice;
        return m;
    }
    if (in.navigation_page) {
        m.line1 = fit(fmt::format("D{}  HDG {}",
                                  in.depth_m ? fmt::format("{:>5.2f}m", std::clamp(*in.depth_m, -9.99, 99.99) + 0.0) : "   -- ",
                                  in.heading_deg ? fmt::format("{:03d}", std::clamp(*in.heading_deg, 0, 359)) : "---"));
    } else {
        m.line1 = fit(fmt::format("T{} H{} B{} G{:.1f}", two_digits(in.temperature_c, -9), two_digits(in.humidity_pct, 0),
                                  two_digits(in.battery_pct, 0), std::clamp(in.gain, 0.0, 1.0)));
    }
    std::string state;
    if (in.leak) {
        state = "LEAK!";
    } else if (!in.propulsion_heard) {
        state = "NO PROP";
    } else if (!in.failsafe.empty()) {
        state = "FS " + in.failsafe;
    } else if (in.restarted && !in.armed) {
        state = "RESTART";
    } else {
        state = in.armed ? (in.hold.empty() ? "ARMED" : "ARM " + in.hold) : "DISARM";
    }
    state.resize(7, ' ');
    m.line2 = fit(fmt::format("{} {:<3} L{:>3}", state, in.pilot.substr(0, 3), std::clamp(in.link_quality_pct, 0, 100)));
    return m;
}

}  // namespace tritonz::gateway
