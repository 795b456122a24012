#include "tritonz/sensing/monitors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tritonz::sensing {

std::string ErrorLog::on_error(const std::string& what, const std::string& error, TimePoint now) {
    ++count_;
    if (last_line_ && now - *last_line_ < period_) {
        return {};
    }
    const auto since = count_ - count_at_last_line_;
    last_line_ = now;
    count_at_last_line_ = count_;
    return fmt::format("{}: {} ({} failed read{} since the last report, {} in all)", what, error, since,
                       since == 1 ? "" : "s", count_);
}

std::string EnvironmentMonitor::on_read(const Raw<EnvironmentValue>& r, TimePoint now) {
    if (r.value) {
        value_ = *r.value;
        valid_ = true;
        failures_in_row_ = 0;
        next_read_ = now + std::max(params_.interval, params_.min_interval);
        return {};
    }
    ++failures_in_row_;
    // A retry waits the sensor's minimum interval; after the last retry the reading is invalid
    // until a read succeeds again.
    if (failures_in_row_ > params_.retries) {
        valid_ = false;
        next_read_ = now + std::max(params_.interval, params_.min_interval);
    } else {
        next_read_ = now + params_.min_interval;
    }
    return log_.on_error("DHT11", r.error, now);
}

BatteryMonitor::BatteryMonitor(BatteryParams p)
    : params_(p), curve_(BatteryCurve::typical_lipo(p.pack.cells)), low_(p.debounce, p.debounce),
      critical_(p.debounce, p.debounce) {}

std::string BatteryMonitor::on_read(const Raw<BatteryValue>& r, TimePoint now) {
    const bool plausible = r.value && std::isfinite(r.value->voltage_v) && std::isfinite(r.value->current_a) &&
                           r.value->voltage_v >= 0 && r.value->voltage_v <= 60 && std::abs(r.value->current_a) <= 200;
    if (!plausible) {
        valid_ = false;  // the alarms keep their state: a dead ADC neither raises nor clears them
        const std::string why =
            r.value ? fmt::format("implausible reading {:.2f} V, {:.2f} A", r.value->voltage_v, r.value->current_a) : r.error;
        return log_.on_error("battery ADC", why, now);
    }
    value_ = *r.value;
    valid_ = true;
    // The resting voltage: under load the pack sags by I * R, which is not charge gone.
    remaining_pct_ = curve_.remaining_at(value_.voltage_v + std::max(0.0, value_.current_a) * params_.pack.internal_resistance_ohm);
    const double h = params_.hysteresis_pct;
    low_.update(remaining_pct_ < params_.low_pct, remaining_pct_ > params_.low_pct + h, now);
    critical_.update(remaining_pct_ < params_.critical_pct, remaining_pct_ > params_.critical_pct + h, now);
    return {};
}

std::string LeakMonitor::on_probe(const Raw<bool>& wet, TimePoint now) {
    if (!wet.value) {
        valid_ = false;  // the alarm keeps its state: an unreadable probe does not mean dry
        return log_.on_error("leak probe", wet.error, now);
    }
    valid_ = true;
    wet_.update(*wet.value, now);
    return {};
}

void LeakMonitor::on_humidity(double humidity_pct, TimePoint now) {
    humidity_.emplace_back(now, humidity_pct);
    while (!humidity_.empty() && now - humidity_.front().first > params_.humidity_window) {
        humidity_.pop_front();
    }
    const double lowest = std::min_element(humidity_.begin(), humidity_.end(), [](const auto& a, const auto& b) {
                              return a.second < b.second;
                          })->second;
    humidity_warning_ = humidity_pct - lowest >= params_.humidity_rise_pct;
}

EnvironmentParams load_environment_params(const ConfigSection& s) {
    EnvironmentParams p;
    p.interval = from_seconds(s.number("interval_s", 2.0, 1.0, 60.0));
    p.retries = static_cast<int>(s.integer("retries", p.retries, 0, 5));
    return p;
}

BatteryParams load_battery_params(const ConfigSection& s) {
    BatteryParams p;
    p.pack = load_battery_pack(s);
    p.low_pct = s.number("low_pct", p.low_pct, 1, 90);
    p.critical_pct = s.number("critical_pct", p.critical_pct, 0, 80);
    if (p.critical_pct >= p.low_pct) {
        s.fail("critical_pct", "must be under low_pct");
    }
    p.hysteresis_pct = s.number("hysteresis_pct", p.hysteresis_pct, 0, 20);
    p.debounce = from_seconds(s.number("debounce_s", 10.0, 0.0, 120.0));
    return p;
}

LeakParams load_leak_params(const ConfigSection& s) {
    LeakParams p;
    p.debounce = from_seconds(s.number("debounce_s", 0.5, 0.0, 10.0));
    p.dry_after = from_seconds(s.number("dry_after_s", 5.0, 0.0, 600.0));
    p.humidity_rise_pct = s.number("humidity_rise_pct", p.humidity_rise_pct, 1, 50);
    p.humidity_window = from_seconds(s.number("humidity_window_s", 60.0, 5.0, 3600.0));
    return p;
}

}  // namespace tritonz::sensing
