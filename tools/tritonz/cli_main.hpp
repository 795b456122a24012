#pragma once
// What the two executables of the CLI share: `tritonz` (every verb that needs no OpenCV) and
// `tritonz-imaging` (the verbs that draw or decode pictures), so that `tritonz arm` does not load
// OpenCV's two hundred libraries (about 0.2 s before main and 0.1 s at exit on the development
// machine) on every call.

#include <functional>

#include "context.hpp"

namespace tritonz::cli {

// The nouns tritonz-imaging holds, described once for both executables' help.
inline constexpr const char* kTrialDescription = "pool trials: the paper's surge, depth and heading hold";
inline constexpr const char* kVideoDescription = "the camera's frames: save them, or view them in a window";
inline constexpr const char* kBagDescription = "recordings (MCAP): info, export, plot, repair";

// Parses argv with the global options and the verbs `add_verbs` registers, runs the verb and
// returns the exit status; usage errors name the verbs there are.
int run_cli(int argc, char** argv, const std::function<void(CLI::App&, Context&)>& add_verbs);

// The verbs of tritonz-imaging, as `tritonz` offers them: the noun is parsed no further here and
// the whole command line is handed to tritonz-imaging (next to this executable) by exec.
void add_imaging_noun(CLI::App& app, Context& ctx, const std::string& noun, const std::string& description, char** argv);

// Hands the whole command line to `executable`, installed next to this one (tritonz-imaging,
// tritonz-gamepad); returns only when that fails, after saying so (`verbs`: what is there).
void exec_sibling(Context& ctx, const std::string& executable, char** argv, const std::string& verbs);

// `tritonz teleop`: the keyboard here; --gamepad hands over to tritonz-gamepad.
void add_teleop(CLI::App& app, Context& ctx, char** argv);

}  // namespace tritonz::cli
