#pragma once
// The handheld's 16x2 LCD, laid out from what the gateway knows:
//   T21.5C H45% B87%     hull air, humidity, battery remaining ("--" when not valid)
//   ARMED   HND L 98     state (or the failsafe or leak), who drives, link quality %
// Pure text so the layout is tested without a radio.

#include <optional>
#include <string>

#include "tritonz/common/serial_protocol.hpp"

namespace tritonz::gateway {

struct LcdInputs {
    std::optional<double> temperature_c, humidity_pct, battery_pct;  // nullopt: not valid or not heard
    bool leak = false;
    bool propulsion_heard = false;
    bool armed = false;
    std::string failsafe;        // short reason, "" when none ("LEAK", "LINK", "BATT"...)
    std::string pilot;           // who drives: "HND", "TOP", "WEB", "AUT", "TST", "---"
    bool handheld_in_control = false;
    int link_quality_pct = 0;
};

serial::LcdTextMsg lay_out_lcd(const LcdInputs& in);

}  // namespace tritonz::gateway
