// tritonz-gamepad: `tritonz teleop --gamepad`, flying from a gamepad through SDL2 (`tritonz`
// hands the command line over by exec, so that only this executable loads SDL and its libraries).
#include <iostream>

#include "cli_main.hpp"
#include "gamepad_sdl.hpp"
#include "teleop_session.hpp"

namespace tritonz::cli {

namespace {

class GamepadInput final : public TeleopInput {
public:
    GamepadInput(GamepadMapping mapping, const std::string& wanted, const std::string& script)
        : pilot_(std::move(mapping)), pad_(wanted) {
        if (!script.empty()) {
            script_.emplace(script);
            if (!pad_.attach_virtual()) {
                throw std::runtime_error(std::string("SDL cannot attach its virtual pad: ") + SDL_GetError());
            }
        }
    }

    TeleopAction key(char c, TimePoint) override { return TeleopKeys::action(c); }  // the sticks move only from the pad
    std::vector<TeleopAction> poll(TimePoint now) override {
        if (script_) {
            for (auto& line : script_->apply(pad_)) {
                logs_.push_back(std::move(line));
            }
        }
        const auto p = pad_.poll();
        if (p.lost) {
            pilot_.lost(*p.lost);
        }
        if (p.opened) {
            logs_.push_back("gamepad: " + *p.opened + ": centre the sticks to drive");
        }
        if (!p.report) {
            if (!said_none_) {
                logs_.push_back("gamepad: looking for " + pad_.wanted_text() + "; nothing is sent until one is there");
                said_none_ = true;
            }
            return {};
        }
        said_none_ = false;
        return pilot_.report(*p.report, now);
    }
    std::optional<TeleopCommand> command(TimePoint now) override { return pilot_.command(now); }
    GripperKey gripper(TimePoint now) override { return pilot_.gripper(now); }
    std::optional<std::string> arm_refusal(TimePoint now) const override { return pilot_.arm_refusal(now); }
    std::string text(TimePoint now) const override { return pilot_.text(now); }
    double gain() const override { return pilot_.gain(); }
    std::optional<std::string> take_log() override {
        if (auto l = pilot_.take_log()) {
            logs_.push_back(std::move(*l));
        }
        if (logs_.empty()) {
            return std::nullopt;
        }
        auto out = std::move(logs_.front());
        logs_.erase(logs_.begin());
        return out;
    }

private:
    GamepadPilot pilot_;
    SdlGamepad pad_;
    std::optional<VirtualPadScript> script_;
    std::vector<std::string> logs_;
    bool said_none_ = false;
};

std::string help(const GamepadMapping& m) {
    const auto b = [&](PadFunction f) {
        const int i = m.button(f);
        return i < 0 ? std::string("-") : std::string(kPadButtonNames[static_cast<std::size_t>(i)]);
    };
    return fmt::format(
        "sticks: surge {} sway {} heave {} yaw {}; {} arm, {} disarm, {}/{} gripper open/close (held), {}/{} gain -/+, "
        "{} centre (neutral until the sticks are centred)\n{} manual, {} depth hold, {} heading hold, {} stabilize; "
        "keys: x arm, space disarm, 1-4 modes, Esc quit (mapping: {})",
        kPadAxisNames[static_cast<std::size_t>(m.drive[0].axis)], kPadAxisNames[static_cast<std::size_t>(m.drive[1].axis)],
        kPadAxisNames[static_cast<std::size_t>(m.drive[2].axis)], kPadAxisNames[static_cast<std::size_t>(m.drive[3].axis)],
        b(PadFunction::Arm), b(PadFunction::Disarm), b(PadFunction::GripperOpen), b(PadFunction::GripperClose),
        b(PadFunction::GainDown), b(PadFunction::GainUp), b(PadFunction::Centre), b(PadFunction::Manual), b(PadFunction::DepthHold),
        b(PadFunction::HeadingHold), b(PadFunction::Stabilize), m.origin);
}

void add_gamepad_teleop(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<TeleopOptions>();
    auto* cmd = add_teleop_command(app, *o, "fly from a gamepad (SDL2)");
    cmd->callback([&ctx, o] {
        try {
            const auto mapping = GamepadMapping::find(o->mapping);
            if (o->show_mapping) {
                std::cout << mapping.yaml();
                return;
            }
            GamepadInput input(mapping, o->pad, o->virtual_pad);
            ctx.exit_code = run_teleop_session(ctx, o->strength, input, "tritonz teleop --gamepad", help(mapping));
        } catch (const ConfigError& e) {
            fail(ctx, e.what());
        } catch (const std::runtime_error& e) {
            fail(ctx, e.what());
        }
    });
}

}  // namespace

}  // namespace tritonz::cli

int main(int argc, char** argv) {
    return tritonz::cli::run_cli(argc, argv, [](CLI::App& app, tritonz::cli::Context& ctx) { tritonz::cli::add_gamepad_teleop(app, ctx); });
}
