#pragma once
// The paper's motion trial (section IV-A, Table II): drive full surge and time 400 cm.
// Works on any series of (time, position, speed), from the offline simulator or from
// sim/ground_truth of a live vehicle, so both report the same figures.

#include <vector>

namespace tritonz {

struct TrialSample {
    double time_s;
    double distance_m;  // from the start point
    double speed_mps;   // over ground
};

struct TrialResult {
    bool completed = false;       // the target distance was reached
    double target_m = 4.0;
    double time_s = 0.0;          // to the target, interpolated between samples
    double average_speed_mps = 0.0;
    double top_speed_mps = 0.0;
    double time_to_top_speed_s = 0.0;  // first time within 5 % of top speed
};

TrialResult analyze_surge_trial(const std::vector<TrialSample>& samples, double target_m = 4.0);

}  // namespace tritonz
