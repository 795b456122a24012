// tritonz teleop: fly the vehicle from the terminal keyboard at 20 Hz, with a live status line.
// With --gamepad the command line goes to tritonz-gamepad, which links SDL2 (this executable
// stays light: every `tritonz arm` loads it).
#include <iostream>

#include "cli_main.hpp"
#include "gamepad_mapping.hpp"
#include "teleop_keys.hpp"
#include "teleop_session.hpp"

namespace tritonz::cli {

namespace {

class KeyboardInput final : public TeleopInput {
public:
    TeleopAction key(char c, TimePoint now) override { return keys_.press(c, now); }
    std::optional<TeleopCommand> command(TimePoint now) override { return keys_.command(now); }
    GripperKey gripper(TimePoint now) override { return keys_.gripper(now); }
    double gain() const override { return keys_.gain(); }

private:
    TeleopKeys keys_;
};

}  // namespace

void add_teleop(CLI::App& app, Context& ctx, char** argv) {
    auto o = std::make_shared<TeleopOptions>();
    auto* cmd = add_teleop_command(app, *o, "fly from the keyboard (" + TeleopKeys::help() + "), or with --gamepad from a pad");
    cmd->callback([&ctx, o, argv] {
        if (o->show_mapping) {
            try {
                std::cout << GamepadMapping::find(o->mapping).yaml();
            } catch (const ConfigError& e) {
                fail(ctx, e.what());
            }
            return;
        }
        if (o->gamepad->count() > 0) {
            exec_sibling(ctx, "tritonz-gamepad", argv, "teleop --gamepad");
            return;
        }
        if (!o->virtual_pad.empty() || !o->mapping.empty()) {
            usage_fail(ctx, "--virtual-pad and --mapping go with --gamepad (or --show-mapping)");
            return;
        }
        KeyboardInput keys;
        ctx.exit_code = run_teleop_session(ctx, o->strength, keys, "tritonz teleop", TeleopKeys::help());
    });
}

}  // namespace tritonz::cli
