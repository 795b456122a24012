#pragma once
// The depth and heading trials' figures, from a series of (time, target, measured): each step of
// the target gives its overshoot, its settling time and the fastest rate the vehicle reached;
// every phase, once settled, the largest error over its last seconds (the hold that waves test).
// Free of DDS, so the CLI's live trial and the offline simulator run report the same numbers.

#include <optional>
#include <string>
#include <vector>

namespace tritonz::cli {

struct HoldTrialSample {
    double time_s;
    double target;    // metres, or degrees for a heading
    double measured;
};

struct HoldPhase {
    double start_s = 0;        // from the series' first sample: where the target took this value
    double end_s = 0;
    double from = 0, to = 0;   // the target before (the measured value for the first phase) and during
    double step = 0;           // to - from, the short way round for a heading
    double overshoot = 0;      // past `to`, away from `from`, in the unit; 0 when it never passed
    double overshoot_percent = 0;  // of the step's size
    std::optional<double> settle_s;  // from start_s until the error stayed within the tolerance
    // The largest |error| over the phase's last `hold_window_s` (settled or not: a hold that
    // wanders out of the band counts); empty for a phase shorter than the window.
    std::optional<double> held_max_error;
    // The fastest the measured value moved toward `to`, over half a second: what bounds the
    // settling time of a vehicle whose thrust is at its limit (unit per second).
    double peak_rate = 0;
};

struct HoldTrialResult {
    std::vector<HoldPhase> phases;
};

// The least time the step could settle in at the phase's peak rate: the distance to the edge of
// the band over that rate (infinite when the value never moved toward the target).
double rate_bound_s(const HoldPhase& p, double tolerance);
// The settling time a step is held to: `target_s`, or, where the vehicle cannot move fast enough
// for that, 1.8 times its rate bound (it must also speed up from rest and slow down: the
// simulator's holds settle in 1.4-1.7 times it, the slowest going down, where 0.68 N of net
// thrust moves 23 kg of vehicle and entrained water).
double settling_allowed_s(const HoldPhase& p, double tolerance, double target_s);

// `tolerance`: the settling band (5 cm, 2 degrees). `angular`: values in degrees, differences
// taken the short way round. A target change smaller than 1e-6 is no step.
HoldTrialResult analyze_hold_trial(const std::vector<HoldTrialSample>& samples, double tolerance, bool angular,
                                   double hold_window_s = 5.0);

// CSV: time_s, target, measured, error, in `unit` ("m" or "deg").
void write_hold_trial_csv(const std::string& path, const std::vector<HoldTrialSample>& samples, const std::string& unit);

}  // namespace tritonz::cli
