#pragma once
// What the pool trials share: finding the vehicle, the simulator's water, the files' names.
#include <functional>
#include <string>

#include "cli_main.hpp"

namespace tritonz::cli {

// A stamp for file names, so a second run never overwrites the first one's CSV and PNG.
std::string trial_file_stamp();
// Polls `found` for up to 5 s; false when it never held (or on shutdown).
bool wait_for_vehicle(Context& ctx, const std::function<bool()>& found);
// With a simulator in the data space (a reader of sim/control): the vehicle back at its start
// pose, in still water or the waves; true then. Without one, a wave trial asks for real waves.
bool set_up_water(Writer<msg::SimControl>& control, bool waves);
// The simulator's scenario by name, as a trial leaves it.
void set_scenario(Writer<msg::SimControl>& control, const std::string& scenario);

}  // namespace tritonz::cli
