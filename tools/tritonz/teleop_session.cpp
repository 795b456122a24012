#include "teleop_session.hpp"

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <iostream>
#include <mutex>
#include <thread>

#include "compass.hpp"
#include "raw_terminal.hpp"
#include "teleop_screen.hpp"
#include "tritonz/runtime/latest.hpp"
#include "tritonz/runtime/message_fields.hpp"
#include "tritonz/runtime/pilot_client.hpp"
#include "vehicle_modes.hpp"

namespace tritonz::cli {

namespace {

// The arming thread's answers, taken by the screen loop.
class Note {
public:
    void set(std::string text) {
        std::lock_guard lock(mutex_);
        text_ = std::move(text);
    }
    std::optional<std::string> take() {
        std::lock_guard lock(mutex_);
        auto out = std::move(text_);
        text_.reset();
        return out;
    }

private:
    std::mutex mutex_;
    std::optional<std::string> text_;
};

std::optional<PropulsionSeen> seen_of(const std::optional<msg::PropulsionStatus>& s, std::uint32_t strength) {
    if (!s) {
        return std::nullopt;
    }
    const auto& e = s->last_event();
    std::string hold;
    if (s->mode() != msg::VEHICLE_MODE_MANUAL) {
        hold = msg::enum_short_name(s->mode());
        // Targets only while a hold runs: before the arm they are not the ones it will hold
        // (arming holds where the vehicle is), in a failsafe nothing holds.
        const bool running = s->armed() && !s->failsafe_active();
        if (running && holds_depth(s->mode())) {
            hold += fmt::format(" {:.2f} m", s->depth_target_m());
        }
        if (running && holds_heading(s->mode())) {
            hold += fmt::format(" {:03d}", compass_deg(s->heading_target_rad()));
        }
    }
    if (s->holding_depth_on_pilot_loss()) {
        hold += " HOLDING DEPTH (pilot lost)";
    }
    return PropulsionSeen{s->armed(), s->failsafe_active(), msg::enum_short_name(s->failsafe_reason()),
                          describe_in_control(*s), s->gain(), outranked_by(*s, strength).value_or(""),
                          s->armed_state_by().to_string(),
                          e.stamp_ns() == 0 ? std::string() : msg::enum_short_name(e.reason()) + ": " + e.detail().to_string(),
                          hold};
}

msg::VehicleMode mode_of(TeleopAction a) {
    switch (a) {
        case TeleopAction::ModeDepthHold: return msg::VEHICLE_MODE_DEPTH_HOLD;
        case TeleopAction::ModeHeadingHold: return msg::VEHICLE_MODE_HEADING_HOLD;
        case TeleopAction::ModeStabilize: return msg::VEHICLE_MODE_STABILIZE;
        default: return msg::VEHICLE_MODE_MANUAL;
    }
}

}  // namespace

int run_teleop_session(Context& ctx, std::uint32_t strength, TeleopInput& input, const std::string& title,
                       const std::string& help) {
    Participant p(ctx.dds);
    PilotClient pilot(p, msg::PILOT_SOURCE_TOPSIDE, "tritonz-teleop", strength);
    GripperClient gripper(p, msg::PILOT_SOURCE_TOPSIDE, strength);
    Latest<msg::Depth> depth(p, topics::sensing_depth);
    Latest<msg::Attitude> attitude(p, topics::sensing_attitude);
    GripperKey last_grip = GripperKey::Released;
    RawTerminal terminal("teleop");
    SteadyClock clock;
    std::cout << title << ", vehicle '" << ctx.dds.vehicle << "' (strength " << strength << ")\n" << help << "\n";

    Note note;
    TeleopScreen screen;
    std::thread arming;
    std::atomic<bool> answering{false};
    bool quit = false;
    const auto act = [&](TeleopAction action) {
        if (action == TeleopAction::Quit) {
            quit = true;
            return;
        }
        if (action == TeleopAction::None) {
            return;
        }
        if (action == TeleopAction::Arm) {
            if (auto refused = input.arm_refusal(clock.now())) {
                screen.answer(std::move(*refused), clock.now());
                return;
            }
        }
        // Answered off the loop thread, so commands keep flowing while propulsion decides; a second
        // request meanwhile is refused rather than waited for, which would stop the commands.
        if (answering) {
            screen.answer("busy: the last request is still being answered", clock.now());
            return;
        }
        if (arming.joinable()) {
            arming.join();
        }
        answering = true;
        arming = std::thread([&pilot, &ctx, &note, &answering, action] {
            const auto timeout = std::chrono::seconds(2);
            const auto r = action == TeleopAction::Arm      ? pilot.arm(timeout, ctx.shutdown)
                           : action == TeleopAction::Disarm ? pilot.disarm(timeout, ctx.shutdown)
                                                            : pilot.set_mode(mode_of(action), timeout, ctx.shutdown);
            note.set(r.message);
            answering = false;
        });
    };

    const Duration period = std::chrono::milliseconds(50);
    TimePoint next = clock.now();
    while (!quit && !ctx.shutdown->requested()) {
        pollfd pfd{STDIN_FILENO, POLLIN, 0};
        const auto wait_ms = std::max<long>(0, std::chrono::duration_cast<std::chrono::milliseconds>(next - clock.now()).count());
        if (poll(&pfd, 1, static_cast<int>(wait_ms)) > 0) {
            char buf[32];
            const ssize_t n = read(STDIN_FILENO, buf, sizeof(buf));
            for (ssize_t i = 0; i < n && !quit; ++i) {
                act(input.key(buf[i], clock.now()));
            }
        }
        if (clock.now() < next) {
            continue;
        }
        next += period;
        for (const auto a : input.poll(clock.now())) {
            act(a);
        }
        const auto c = input.command(clock.now());
        if (c) {
            msg::PilotCommand cmd;
            cmd.surge(static_cast<float>(c->surge));
            cmd.sway(static_cast<float>(c->sway));
            cmd.heave(static_cast<float>(c->heave));
            cmd.yaw(static_cast<float>(c->yaw));
            cmd.gain(static_cast<float>(c->gain));
            pilot.send(cmd);
        }
        const GripperKey grip = input.gripper(clock.now());
        if (grip != GripperKey::Released) {
            gripper.send(grip == GripperKey::Open ? msg::GRIPPER_ACTION_OPEN : msg::GRIPPER_ACTION_CLOSE);
        } else if (last_grip != GripperKey::Released) {
            gripper.send(msg::GRIPPER_ACTION_STOP);  // released: hold here now, not after the timeout
        }
        last_grip = grip;

        const TimePoint now = clock.now();
        if (auto log = input.take_log()) {
            std::cout << "\r\033[K" << *log << "\n";
        }
        if (auto answer = note.take()) {
            screen.answer(std::move(*answer), now);
        }
        std::string line = screen.propulsion_text(seen_of(pilot.propulsion().status(), strength), pilot.propulsion().status_age(),
                                                  c ? c->gain : input.gain());
        NavigationSeen nav;
        if (const auto d = depth.value()) {
            nav.depth_m = d->depth_m();
            nav.depth_age = depth.age();
            nav.depth_valid = d->valid();
        }
        if (const auto a = attitude.value()) {
            nav.heading_deg = compass_deg(a->heading_rad());
            nav.heading_age = attitude.age();
            nav.heading_valid = a->valid();
        }
        line += " | " + TeleopScreen::navigation_text(nav);
        if (const auto own = input.text(now); !own.empty()) {
            line += " | " + own;
        }
        if (c) {
            line += fmt::format(" | surge {:+.2f} sway {:+.2f} heave {:+.2f} yaw {:+.2f} gain {:.1f}", c->surge, c->sway, c->heave,
                                c->yaw, c->gain);
        } else {
            line += " | NOT SENDING";
        }
        if (grip != GripperKey::Released) {
            line += grip == GripperKey::Open ? " | gripper opening" : " | gripper closing";
        }
        if (const auto answer = screen.answer_text(now); !answer.empty()) {
            line += " | " + answer;
        }
        std::cout << "\r\033[K" << line << std::flush;
    }
    // Neutral before leaving, so propulsion does not wait out the failsafe on a held stick.
    pilot.send_neutral(static_cast<float>(input.gain()));
    if (arming.joinable()) {
        arming.join();
    }
    std::cout << "\nteleop ended; pilot input stops, propulsion goes neutral after its timeout\n";
    return 0;
}

}  // namespace tritonz::cli

namespace tritonz::cli {

CLI::App* add_teleop_command(CLI::App& app, TeleopOptions& o, const std::string& description) {
    o.strength = ownership_strength(msg::PILOT_SOURCE_TOPSIDE);
    auto* cmd = app.add_subcommand("teleop", description);
    cmd->add_option("--strength", o.strength, "ownership strength on pilot/command")->capture_default_str();
    o.gamepad = cmd->add_option("--gamepad", o.pad,
                                "fly from a gamepad (SDL2): the first one, or the one at INDEX, or the first whose name has NAME")
                    ->expected(0, 1)
                    ->type_name("[INDEX|NAME]");
    cmd->add_option("--mapping", o.mapping,
                    "gamepad mapping file (default: ~/.config/tritonz/gamepad.yaml, then /etc/tritonz/gamepad.yaml, "
                    "else built in)");
    cmd->add_flag("--show-mapping", o.show_mapping, "print the gamepad mapping in use, as a gamepad.yaml, and exit");
    cmd->add_option("--virtual-pad", o.virtual_pad,
                    "with --gamepad: attach SDL's virtual pad, driven by the lines of FILE (a FIFO): "
                    "'axis NAME VALUE', 'button NAME 0|1', 'detach', 'attach'");
    return cmd;
}

}  // namespace tritonz::cli
