#include "tritonz/common/surge_trial.hpp"

#include <algorithm>

namespace tritonz {

TrialResult analyze_surge_trial(const std::vector<TrialSample>& samples, double target_m) {
    TrialResult r;
    r.target_m = target_m;
    if (samples.empty()) {
        return r;
    }
    const double t0 = samples.front().time_s;
    std::size_t end = samples.size();
    for (std::size_t i = 1; i < samples.size(); ++i) {
        if (samples[i].distance_m >= target_m) {
            const auto& a = samples[i - 1];
            const auto& b = samples[i];
            const double f = b.distance_m > a.distance_m ? (target_m - a.distance_m) / (b.distance_m - a.distance_m) : 1.0;
            r.completed = true;
            r.time_s = a.time_s + f * (b.time_s - a.time_s) - t0;
            end = i + 1;
            break;
        }
    }
    if (!r.completed) {
        r.time_s = samples.back().time_s - t0;
    }
    const auto top = std::max_element(samples.begin(), samples.begin() + static_cast<long>(end),
                                      [](const auto& a, const auto& b) { return a.speed_mps < b.speed_mps; });
    r.top_speed_mps = top->speed_mps;
    for (std::size_t i = 0; i < end; ++i) {
        if (samples[i].speed_mps >= 0.95 * r.top_speed_mps) {
            r.time_to_top_speed_s = samples[i].time_s - t0;
            break;
        }
    }
    const double distance = r.completed ? target_m : samples.back().distance_m;
    r.average_speed_mps = r.time_s > 0 ? distance / r.time_s : 0.0;
    return r;
}

}  // namespace tritonz
