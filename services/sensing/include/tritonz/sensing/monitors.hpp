#pragma once
// What sensing makes of raw readings, free of DDS and hardware: validity (a failed read is
// counted and marks the reading invalid, never shown as fresh), the DHT11's retry schedule,
// battery charge from the pack's discharge curve with low and critical alarms (debounced, with
// hysteresis), and the leak probe debounced plus a fast hull-humidity rise as an early warning.
// Time comes from the caller; all of it is tested against a fake clock.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>

#include "tritonz/common/battery_curve.hpp"
#include "tritonz/common/clock.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/common/debounce.hpp"

namespace tritonz::sensing {

// One read of a sensor: a value, or why there is none.
template <class T>
struct Raw {
    std::optional<T> value;
    std::string error;  // set when value is empty
};

struct EnvironmentValue {
    double temperature_c = 0;
    double humidity_pct = 0;
};
struct BatteryValue {
    double voltage_v = 0;
    double current_a = 0;
};

// Counting failures, logging them at a bounded rate: every failure is counted, at most one
// line per `period` says how many and the latest reason.
class ErrorLog {
public:
    explicit ErrorLog(Duration period = std::chrono::seconds(10)) : period_(period) {}
    // Returns the line to log now, or empty.
    std::string on_error(const std::string& what, const std::string& error, TimePoint now);
    std::uint32_t count() const { return count_; }

private:
    Duration period_;
    std::uint32_t count_ = 0;
    std::uint32_t count_at_last_line_ = 0;
    std::optional<TimePoint> last_line_;
};

struct EnvironmentParams {
    Duration interval = std::chrono::seconds(2);        // between reads
    Duration min_interval = std::chrono::seconds(1);    // the DHT11 answers no faster
    int retries = 2;                                    // extra reads after a failure, min_interval apart
};

class EnvironmentMonitor {
public:
    explicit EnvironmentMonitor(EnvironmentParams p) : params_(p) {}
    bool due(TimePoint now) const { return !next_read_ || now >= *next_read_; }
    // Returns a log line when one is due (bounded rate), else empty.
    std::string on_read(const Raw<EnvironmentValue>& r, TimePoint now);
    bool valid() const { return valid_; }
    const EnvironmentValue& value() const { return value_; }  // the last good read
    std::uint32_t errors() const { return log_.count(); }

private:
    EnvironmentParams params_;
    std::optional<TimePoint> next_read_;
    int failures_in_row_ = 0;
    bool valid_ = false;
    EnvironmentValue value_;
    ErrorLog log_;
};

struct BatteryParams {
    BatteryPack pack;
    double low_pct = 25;
    double critical_pct = 10;
    double hysteresis_pct = 5;
    Duration debounce = std::chrono::seconds(10);
};

class BatteryMonitor {
public:
    explicit BatteryMonitor(BatteryParams p);
    std::string on_read(const Raw<BatteryValue>& r, TimePoint now);
    bool valid() const { return valid_; }
    const BatteryValue& value() const { return value_; }
    double remaining_pct() const { return remaining_pct_; }
    bool low() const { return low_.active(); }
    bool critical() const { return critical_.active(); }
    std::uint32_t errors() const { return log_.count(); }

private:
    BatteryParams params_;
    BatteryCurve curve_;
    bool valid_ = false;
    BatteryValue value_;
    double remaining_pct_ = 0;
    Debounced low_;
    Debounced critical_;
    ErrorLog log_;
};

struct LeakParams {
    Duration debounce = std::chrono::milliseconds(500);  // a wet probe counts after this
    Duration dry_after = std::chrono::seconds(5);        // and clears after this dry
    double humidity_rise_pct = 8;                        // early warning: this much rise ...
    Duration humidity_window = std::chrono::seconds(60); // ... within this
};

class LeakMonitor {
public:
    explicit LeakMonitor(LeakParams p) : params_(p), wet_(p.debounce, p.dry_after) {}
    std::string on_probe(const Raw<bool>& wet, TimePoint now);
    void on_humidity(double humidity_pct, TimePoint now);
    bool detected() const { return wet_.active(); }
    bool humidity_warning() const { return humidity_warning_; }
    bool valid() const { return valid_; }

private:
    LeakParams params_;
    Debounced wet_;
    bool valid_ = false;
    bool humidity_warning_ = false;
    std::deque<std::pair<TimePoint, double>> humidity_;
    ErrorLog log_;
};

EnvironmentParams load_environment_params(const ConfigSection& s);
BatteryParams load_battery_params(const ConfigSection& s);
LeakParams load_leak_params(const ConfigSection& s);

}  // namespace tritonz::sensing
