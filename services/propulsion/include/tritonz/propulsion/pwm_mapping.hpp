#pragma once
// Effort to ESC pulse width, per thruster: wiring reversal, a dead band around neutral, and the
// ESC's range (default 1100-1900 us, neutral 1500).

#include <cstdint>
#include <string>

namespace tritonz::propulsion {

struct PwmRange {
    std::uint16_t min_us = 1100;
    std::uint16_t neutral_us = 1500;
    std::uint16_t max_us = 1900;
    double dead_band = 0.02;  // |effort| below this is sent as neutral
};

struct ThrusterChannel {
    std::string name;
    int channel = 0;       // output channel on the PWM device
    bool reverse = false;  // motor wired or propeller mounted backwards
};

// Non-finite efforts map to neutral: a bad number must never reach an ESC.
std::uint16_t effort_to_pwm(double effort, const PwmRange& range, bool reverse);

}  // namespace tritonz::propulsion
