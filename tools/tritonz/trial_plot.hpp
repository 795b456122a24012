#pragma once
#include <string>
#include <vector>

#include "tritonz/common/surge_trial.hpp"

namespace tritonz::cli {

// Displacement and velocity over time, one panel each, like the paper's motion figures.
// Throws std::runtime_error when the file cannot be written.
void write_trial_png(const std::string& path, const std::vector<TrialSample>& samples, const std::string& title,
                     const TrialResult& result);
void write_trial_csv(const std::string& path, const std::vector<TrialSample>& samples);

}  // namespace tritonz::cli
