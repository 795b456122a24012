#pragma once
// The handheld's 16x2 LCD, laid out from what the gateway knows (PROTOCOL.md gives the columns):
//   T21 H45 B87 G0.5     hull air C, humidity %, battery remaining % ("--" when not valid), gain
//   ARMED   HND L 98     state (or the failsafe or leak), who drives, link quality %
// With a depth sensor or an IMU, the first line takes turns (every other 2 s, the gateway
// decides) with the depth and heading, and the state names a hold ("ARM DH" in depth hold):
//   D 1.23m  HDG 045     "--" for a reading that is not fresh and valid
// or, for a few seconds after the vehicle refused the handheld's request, the reason over both
// lines. Pure text so the layout is tested without a radio.

#include <optional>
#include <string>

#include "tritonz/common/serial_protocol.hpp"

namespace tritonz::gateway {

struct LcdInputs {
    std::optional<double> temperature_c, humidity_pct, battery_pct;  // nullopt: not valid or not heard
    double gain = 0;             // the handheld's own, [0, 1]
    bool leak = false;
    bool propulsion_heard = false;
    bool armed = false;
    bool restarted = false;      // propulsion was lost while armed and restarted; no arm since
    std::string failsafe;        // short reason, "" when none ("LEAK", "LINK", "BATT"...)
    std::string pilot;           // who drives: "HND", "TOP", "WEB", "AUT", "TST", "---"
    bool handheld_in_control = false;
    int link_quality_pct = 0;
    std::string notice;          // shown instead of both lines when not empty (a refusal)
    std::string hold;            // "DH", "HH", "ST" in a hold mode, "" in MANUAL
    std::optional<double> depth_m;     // nullopt: not fresh and valid
    std::optional<int> heading_deg;    // 0-359
    bool navigation_page = false;      // the first line shows depth and heading
};

// LcdText flag bits (PROTOCOL.md).
inline constexpr std::uint8_t kLcdArmed = 1, kLcdHandheldInControl = 2, kLcdFailsafe = 4, kLcdNotice = 8;

serial::LcdTextMsg lay_out_lcd(const LcdInputs& in);

}  // namespace tritonz::gateway
