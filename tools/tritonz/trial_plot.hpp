#pragma once
#include <string>
#include <utility>
#include <vector>

#include "hold_trial.hpp"
#include "tritonz/common/surge_trial.hpp"

namespace tritonz::cli {

// Displacement and velocity over time, one panel each, like the paper's motion figures.
// Throws std::runtime_error when the file cannot be written.
void write_trial_png(const std::string& path, const std::vector<TrialSample>& samples, const std::string& title,
                     const TrialResult& result);
// Target and measured value over time, and the error below.
void write_hold_trial_png(const std::string& path, const std::vector<HoldTrialSample>& samples, const std::string& title,
                          const std::string& summary, const std::string& unit, bool angular);
// Named series over time, one panel each, stacked: `tritonz bag plot`.
struct PlotSeries {
    std::string name;
    std::vector<std::pair<double, double>> points;  // (time s, value)
};
void write_series_png(const std::string& path, const std::string& title, const std::vector<PlotSeries>& series);
void write_trial_csv(const std::string& path, const std::vector<TrialSample>& samples);

}  // namespace tritonz::cli
