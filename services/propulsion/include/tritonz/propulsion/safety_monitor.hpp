#pragma once
// What sensing reports, turned into what propulsion must do: for a leak, a low or critical
// battery, an over-temperature hull and sensing going silent, each a configured action (warn,
// limit gain, surface, disarm) once its condition has held for its debounce time. The most
// severe active action wins. Free of DDS; time comes from the caller.

#include <array>
#include <optional>
#include <string>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/common/debounce.hpp"

namespace tritonz::propulsion {

enum class SafetyAction { None, Warn, LimitGain, Surface, Disarm };  // rising severity
enum class SafetyCondition { Leak, LowBattery, CriticalBattery, OverTemperature, SensingSilent };
inline constexpr std::size_t kSafetyConditions = 5;

std::string_view action_name(SafetyAction a);        // "surface"
std::string_view condition_name(SafetyCondition c);  // "leak"

struct SafetyRule {
    SafetyAction action = SafetyAction::Warn;
    Duration debounce = std::chrono::seconds(1);
};

struct SafetyParams {
    std::array<SafetyRule, kSafetyConditions> rules{
        SafetyRule{SafetyAction::Surface, std::chrono::seconds(1)},     // leak
        SafetyRule{SafetyAction::LimitGain, std::chrono::seconds(2)},   // low battery
        SafetyRule{SafetyAction::Surface, std::chrono::seconds(2)},     // critical battery
        SafetyRule{SafetyAction::LimitGain, std::chrono::seconds(5)},   // over-temperature
        SafetyRule{SafetyAction::Warn, std::chrono::seconds(0)}};       // sensing silent
    double limit_gain = 0.5;               // the most gain the pilot gets under LimitGain
    double surface_heave = 0.6;            // up-thrust demand while surfacing (heave is + down)
    double over_temperature_c = 55;        // hull air; the Pi throttles near here
    double temperature_hysteresis_c = 3;
    Duration sensing_timeout = std::chrono::seconds(5);  // after sensing was heard once
};

// The `safety` part of propulsion.yaml: per condition {action, debounce_s}, and the numbers.
SafetyParams load_safety_params(const ConfigSection& section);

struct SafetyDemand {
    SafetyAction action = SafetyAction::None;
    SafetyCondition condition = SafetyCondition::Leak;  // the one whose action this is
    std::string detail;                                 // "leak detected (hull): surfacing"
    bool operator==(const SafetyDemand&) const = default;
};

class SafetyMonitor {
public:
    explicit SafetyMonitor(SafetyParams p);

    void on_leak(bool detected, const std::string& location, TimePoint now);
    void on_battery(bool low, bool critical, double remaining_pct, TimePoint now);
    void on_environment(double temperature_c, bool valid, TimePoint now);
    // Advances debounces and the silence timeout; the strongest active demand.
    SafetyDemand update(TimePoint now);

    bool active(SafetyCondition c) const { return debounced_[index(c)].active(); }
    const SafetyParams& params() const { return params_; }

private:
    static std::size_t index(SafetyCondition c) { return static_cast<std::size_t>(c); }
    void heard(TimePoint now);

    SafetyParams params_;
    std::array<bool, kSafetyConditions> raw_{};
    std::array<Debounced, kSafetyConditions> debounced_;
    std::optional<TimePoint> last_heard_;
    std::string leak_location_ = "hull";
    double remaining_pct_ = 0;
    double temperature_c_ = 0;
};

}  // namespace tritonz::propulsion
