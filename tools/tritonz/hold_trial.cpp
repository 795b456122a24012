#include "hold_trial.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace tritonz::cli {

namespace {

double difference(double a, double b, bool angular) {
    double d = a - b;
    if (angular) {
        d = std::remainder(d, 360.0);  // (-180, 180]
    }
    return d;
}

}  // namespace

HoldTrialResult analyze_hold_trial(const std::vector<HoldTrialSample>& samples, double tolerance, bool angular,
                                   double hold_window_s) {
    HoldTrialResult r;
    if (samples.empty()) {
        return r;
    }
    const double t0 = samples.front().time_s;
    std::size_t begin = 0;
    double from = samples.front().measured;
    while (begin < samples.size()) {
        std::size_t end = begin + 1;
        while (end < samples.size() && std::abs(difference(samples[end].target, samples[begin].target, angular)) <= 1e-6) {
            ++end;
        }
        HoldPhase p;
        p.start_s = samples[begin].time_s - t0;
        p.end_s = samples[end - 1].time_s - t0;
        p.from = from;
        p.to = samples[begin].target;
        const double step = difference(p.to, p.from, angular);
        p.step = step;
        const double direction = step >= 0 ? 1.0 : -1.0;
        std::optional<std::size_t> last_outside;
        for (std::size_t i = begin; i < end; ++i) {
            const double e = difference(samples[i].measured, p.to, angular);
            p.overshoot = std::max(p.overshoot, direction * e);
            if (std::abs(e) > tolerance) {
                last_outside = i;
            }
        }
        p.overshoot_percent = std::abs(step) > 1e-9 ? 100.0 * p.overshoot / std::abs(step) : 0.0;
        // Settled: within the band from some sample to the phase's end, that sample included.
        const std::size_t settled_at = last_outside ? *last_outside + 1 : begin;
        if (settled_at < end) {
            p.settle_s = samples[settled_at].time_s - samples[begin].time_s;
        }
        const double window_start = samples[end - 1].time_s - hold_window_s;
        if (samples[begin].time_s <= window_start) {
            double held = 0;
            for (std::size_t i = begin; i < end; ++i) {
                if (samples[i].time_s >= window_start) {
                    held = std::max(held, std::abs(difference(samples[i].measured, p.to, angular)));
                }
            }
            p.held_max_error = held;
        }
        for (std::size_t i = begin, j = begin; i < end; ++i) {
            while (j < end && samples[j].time_s < samples[i].time_s + 0.5) {
                ++j;
            }
            if (j == end) {
                break;
            }
            const double rate = direction * difference(samples[j].measured, samples[i].measured, angular) /
                                (samples[j].time_s - samples[i].time_s);
            p.peak_rate = std::max(p.peak_rate, rate);
        }
        r.phases.push_back(p);
        from = p.to;
        begin = end;
    }
    return r;
}

double rate_bound_s(const HoldPhase& p, double tolerance) {
    const double distance = std::max(0.0, std::abs(p.step) - tolerance);
    return p.peak_rate > 0 ? distance / p.peak_rate : std::numeric_limits<double>::infinity();
}

double settling_allowed_s(const HoldPhase& p, double tolerance, double target_s) {
    return std::max(target_s, 1.8 * rate_bound_s(p, tolerance));
}

void write_hold_trial_csv(const std::string& path, const std::vector<HoldTrialSample>& samples, const std::string& unit) {
    std::ofstream out(path);
    if (!out) {
        throw std::runtime_error("cannot write " + path);
    }
    out << fmt::format("time_s,target_{0},measured_{0},error_{0}\n", unit);
    const double t0 = samples.empty() ? 0.0 : samples.front().time_s;
    const bool angular = unit == "deg";
    for (const auto& s : samples) {
        out << fmt::format("{:.3f},{:.4f},{:.4f},{:.4f}\n", s.time_s - t0, s.target, s.measured,
                           difference(s.measured, s.target, angular));
    }
}

}  // namespace tritonz::cli
