#pragma once
// The teleop loop both terminal surfaces share (`tritonz teleop` from the keyboard and
// `tritonz teleop --gamepad`): pilot commands at 20 Hz from an input, arm/disarm/mode answered off
// the loop thread, and one status line that never shows a stale state as live.

#include <optional>
#include <string>
#include <vector>

#include "context.hpp"
#include "teleop_keys.hpp"

namespace tritonz::cli {

class TeleopInput {
public:
    virtual ~TeleopInput() = default;
    // A key from the terminal; its action (Quit included), or None.
    virtual TeleopAction key(char c, TimePoint now) = 0;
    // Once per tick, before command(): read the device; the actions its buttons gave.
    virtual std::vector<TeleopAction> poll(TimePoint /*now*/) { return {}; }
    // What to publish now; nothing: no command is sent (a lost gamepad), so propulsion's pilot
    // timeout acts.
    virtual std::optional<TeleopCommand> command(TimePoint now) = 0;
    virtual GripperKey gripper(TimePoint now) = 0;
    // An arm asked for now that this input refuses itself (a stick off centre), with the reason.
    virtual std::optional<std::string> arm_refusal(TimePoint /*now*/) const { return std::nullopt; }
    // The input's own part of the status line ("pad surge +0.42 ..."); "" for none.
    virtual std::string text(TimePoint /*now*/) const { return ""; }
    // The gain to send neutral with as teleop ends.
    virtual double gain() const = 0;
    // A line for the terminal above the status line, once per event ("gamepad lost ..."); none.
    virtual std::optional<std::string> take_log() { return std::nullopt; }
};

// Runs until Esc or Ctrl-C; the exit status.
int run_teleop_session(Context& ctx, std::uint32_t strength, TeleopInput& input, const std::string& title,
                       const std::string& help);

}  // namespace tritonz::cli

namespace tritonz::cli {

// `tritonz teleop`'s options, parsed alike by `tritonz` (the keyboard) and by tritonz-gamepad
// (which `tritonz teleop --gamepad` hands the command line to).
struct TeleopOptions {
    std::uint32_t strength = 0;
    CLI::Option* gamepad = nullptr;  // given: fly from a pad; its value an index or part of a name
    std::string pad;
    std::string mapping;             // a gamepad.yaml; empty: the user's or /etc's, else the defaults
    bool show_mapping = false;
    std::string virtual_pad;         // a file (a FIFO) of lines that drive SDL's virtual pad
};
CLI::App* add_teleop_command(CLI::App& app, TeleopOptions& options, const std::string& description);

}  // namespace tritonz::cli
