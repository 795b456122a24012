#include "tritonz/propulsion/safety_monitor.hpp"

#include <fmt/format.h>

namespace tritonz::propulsion {

namespace {
constexpr std::array<std::string_view, 5> kActionNames{"none", "warn", "limit-gain", "surface", "disarm"};
constexpr std::array<std::string_view, kSafetyConditions> kConditionNames{"leak", "low_battery", "critical_battery",
                                                                          "over_temperature", "sensing_silent"};
constexpr std::array<std::string_view, 5> kDoing{"", "warning only", "gain limited", "surfacing", "disarmed"};
}  // namespace

std::string_view action_name(SafetyAction a) { return kActionNames[static_cast<std::size_t>(a)]; }
std::string_view condition_name(SafetyCondition c) { return kConditionNames[static_cast<std::size_t>(c)]; }

SafetyParams load_safety_params(const ConfigSection& s) {
    SafetyParams p;
    for (std::size_t i = 0; i < kSafetyConditions; ++i) {
        const auto rule = s.section(std::string(kConditionNames[i]));
        const std::string a = rule.choice("action", std::string(kActionNames[static_cast<std::size_t>(p.rules[i].action)]),
                                          {"warn", "limit-gain", "surface", "disarm"});
        for (std::size_t k = 1; k < kActionNames.size(); ++k) {
            if (a == kActionNames[k]) {
                p.rules[i].action = static_cast<SafetyAction>(k);
            }
        }
        p.rules[i].debounce = from_seconds(rule.number("debounce_s", to_seconds(p.rules[i].debounce), 0.0, 120.0));
    }
    p.limit_gain = s.number("limit_gain", p.limit_gain, 0.05, 1.0);
    p.surface_heave = s.number("surface_heave", p.surface_heave, 0.05, 1.0);
    p.over_temperature_c = s.number("over_temperature_c", p.over_temperature_c, 20, 100);
    p.sensing_timeout = from_seconds(s.number("sensing_timeout_s", to_seconds(p.sensing_timeout), 1.0, 60.0));
    return p;
}

SafetyMonitor::SafetyMonitor(SafetyParams p)
    : params_(p),
      debounced_{Debounced(p.rules[0].debounce, p.rules[0].debounce), Debounced(p.rules[1].debounce, p.rules[1].debounce),
                 Debounced(p.rules[2].debounce, p.rules[2].debounce), Debounced(p.rules[3].debounce, p.rules[3].debounce),
                 Debounced(p.rules[4].debounce, Duration{0})} {}

void SafetyMonitor::heard(TimePoint now) {
    last_heard_ = now;
    raw_[index(SafetyCondition::SensingSilent)] = false;
}

void SafetyMonitor::on_leak(bool detected, const std::string& location, TimePoint now) {
    heard(now);
    raw_[index(SafetyCondition::Leak)] = detected;
    if (!location.empty()) {
        leak_location_ = location;
    }
}

void SafetyMonitor::on_battery(bool low, bool critical, double remaining_pct, TimePoint now) {
    heard(now);
    raw_[index(SafetyCondition::LowBattery)] = low;
    raw_[index(SafetyCondition::CriticalBattery)] = critical;
    remaining_pct_ = remaining_pct;
}

void SafetyMonitor::on_environment(double temperature_c, bool valid, TimePoint now) {
    heard(now);
    if (!valid) {
        return;  // an unreadable sensor neither raises nor clears the alarm
    }
    temperature_c_ = temperature_c;
    auto& raw = raw_[index(SafetyCondition::OverTemperature)];
    if (temperature_c > params_.over_temperature_c) {
        raw = true;
    } else if (temperature_c < params_.over_temperature_c - params_.temperature_hysteresis_c) {
        raw = false;
    }
}

SafetyDemand SafetyMonitor::update(TimePoint now) {
    if (last_heard_ && now - *last_heard_ > params_.sensing_timeout) {
        raw_[index(SafetyCondition::SensingSilent)] = true;
    }
    SafetyDemand worst;
    for (std::size_t i = 0; i < kSafetyConditions; ++i) {
        if (!debounced_[i].update(raw_[i], now)) {
            continue;
        }
        const SafetyAction a = params_.rules[i].action;
        if (a > worst.action) {
            worst.action = a;
            worst.condition = static_cast<SafetyCondition>(i);
        }
    }
    if (worst.action == SafetyAction::None) {
        return worst;
    }
    const std::string doing(kDoing[static_cast<std::size_t>(worst.action)]);
    switch (worst.condition) {
        case SafetyCondition::Leak: worst.detail = fmt::format("leak detected ({}): {}", leak_location_, doing); break;
        case SafetyCondition::LowBattery: worst.detail = fmt::format("battery low ({:.0f} %): {}", remaining_pct_, doing); break;
        case SafetyCondition::CriticalBattery:
            worst.detail = fmt::format("battery critical ({:.0f} %): {}", remaining_pct_, doing);
            break;
        case SafetyCondition::OverTemperature:
            worst.detail = fmt::format("hull at {:.0f} C: {}", temperature_c_, doing);
            break;
        case SafetyCondition::SensingSilent:
            worst.detail = fmt::format("sensing silent for {:.0f} s: {}", to_seconds(params_.sensing_timeout), doing);
            break;
    }
    return worst;
}

}  // namespace tritonz::propulsion
