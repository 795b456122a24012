// tritonz handheld: plays the handheld's radio, as the vehicle's ESP8266 would deliver it, on a
// pseudo-terminal: button frames at 20 Hz to whoever opens DEVICE (tritonz-gateway), and the
// LCD text that comes back printed. Keys drive it from a terminal; a script (file or standard
// input) drives it from a test. See handheld_script.hpp for the commands.
#include <fmt/format.h>
#include <poll.h>
#include <unistd.h>

#include <deque>
#include <fstream>
#include <iostream>
#include <mutex>
#include <random>
#include <thread>

#include "context.hpp"
#include "handheld_script.hpp"
#include "raw_terminal.hpp"
#include "tritonz/common/clock.hpp"
#include "tritonz/common/serial_protocol.hpp"
#include "tritonz/hardware/serial_port.hpp"
#include "tritonz/runtime/shipped_files.hpp"

namespace tritonz::cli {

namespace {

struct HandheldOptions {
    std::string device;
    std::string script;  // file, "-" for standard input, "" for keys (or stdin when not a terminal)
    std::string config = shipped_config("gateway.yaml");
    double rate_hz = 20;
    int rssi_dbm = -55;
    int boot_id = -1;  // -1: a random one, as a handheld picks at power-up
};

// Commands from a script source, read off the loop thread so a pipe can feed them as it goes.
class StepQueue {
public:
    void push(std::vector<HandheldStep> steps) {
        std::lock_guard lock(mutex_);
        steps_.insert(steps_.end(), steps.begin(), steps.end());
    }
    std::optional<HandheldStep> pop() {
        std::lock_guard lock(mutex_);
        if (steps_.empty()) {
            return std::nullopt;
        }
        auto s = steps_.front();
        steps_.pop_front();
        return s;
    }

private:
    std::mutex mutex_;
    std::deque<HandheldStep> steps_;
};

// Keys as buttons: a key holds its button for a moment; the terminal's auto-repeat keeps it down.
std::uint16_t key_button(char key, const gateway::MappingConfig& m) {
    using A = gateway::ButtonAction;
    const auto bit = [&](A a) { return m.bit[static_cast<std::size_t>(a)] < 0 ? 0 : 1U << m.bit[static_cast<std::size_t>(a)]; };
    switch (key) {
        case 'w': return static_cast<std::uint16_t>(bit(A::Forward));
        case 's': return static_cast<std::uint16_t>(bit(A::Back));
        case 'a': return static_cast<std::uint16_t>(bit(A::YawLeft));
        case 'd': return static_cast<std::uint16_t>(bit(A::YawRight));
        case 'q': return static_cast<std::uint16_t>(bit(A::Port));
        case 'e': return static_cast<std::uint16_t>(bit(A::Starboard));
        case 'r': return static_cast<std::uint16_t>(bit(A::Up));
        case 'f': return static_cast<std::uint16_t>(bit(A::Down));
        case 'o': return static_cast<std::uint16_t>(bit(A::GripperOpen));
        case 'c': return static_cast<std::uint16_t>(bit(A::GripperClose));
        case 'x': return static_cast<std::uint16_t>(bit(A::Arm));
        case ' ': return static_cast<std::uint16_t>(bit(A::Disarm));
        case '+': case '=': return static_cast<std::uint16_t>(bit(A::GainUp));
        case '-': return static_cast<std::uint16_t>(bit(A::GainDown));
        case '2': return static_cast<std::uint16_t>(bit(A::DepthHold));
        case '3': return static_cast<std::uint16_t>(bit(A::HeadingHold));
        default: return 0;
    }
}

int run_handheld(Context& ctx, const HandheldOptions& o) {
    const auto config = ConfigSection::load_file(o.config);
    const auto mapping = gateway::load_mapping(config);
    StepQueue queue;
    const bool keys = o.script.empty() && isatty(STDIN_FILENO);
    std::optional<RawTerminal> terminal;
    std::thread reader;
    std::atomic<bool> reader_done{false};
    if (keys) {
        terminal.emplace("handheld");
        std::cout << "keys: w/s forward/back  a/d yaw  q/e sway  r/f up/down  o/c gripper  +/- gain  x arm  space disarm  2/3 depth/heading hold  Esc quit\n";
    } else {
        // Checked whole before the radio starts when it is a file: a typo at line 9 must not
        // surface half-way through a test.
        std::vector<std::string> lines;
        if (!o.script.empty() && o.script != "-") {
            std::ifstream f(o.script);
            if (!f) {
                return fail(ctx, "cannot read script " + o.script);
            }
            int n = 0;
            for (std::string line; std::getline(f, line);) {
                ++n;
                try {
                    queue.push(parse_handheld_line(line, mapping));
                } catch (const ScriptError& e) {
                    return fail(ctx, fmt::format("{}:{}: {}", o.script, n, e.what()));
                }
            }
        } else {
            reader = std::thread([&] {
                int n = 0;
                for (std::string line; std::getline(std::cin, line);) {
                    ++n;
                    try {
                        queue.push(parse_handheld_line(line, mapping));
                    } catch (const ScriptError& e) {
                        std::cerr << "tritonz handheld: stdin:" << n << ": " << e.what() << " (line ignored)\n";
                    }
                }
                reader_done = true;
            });
            reader.detach();  // a blocked getline must not hold up the exit
        }
    }

    std::random_device entropy;
    std::uint8_t boot_id = o.boot_id >= 0 ? static_cast<std::uint8_t>(o.boot_id)
                                          : static_cast<std::uint8_t>(1 + entropy() % 255);
    auto pty = std::make_unique<hardware::PseudoTerminal>(o.device);
    std::cout << fmt::format("handheld radio on {} ({}), {:.0f} Hz, rssi {} dBm, boot id {}", o.device, pty->slave_path(),
                             o.rate_hz, o.rssi_dbm, boot_id)
              << std::endl;
    SteadyClock clock;
    const Duration period = from_seconds(1.0 / o.rate_hz);
    std::uint16_t held = 0;           // script buttons
    std::array<TimePoint, 16> key_until{};  // keyboard buttons, held until
    std::uint16_t seq = 0;  // PROTOCOL.md: the count starts at 1 at each power-up
    int corrupt_left = 0;
    int replay_left = 0;
    std::deque<std::vector<std::uint8_t>> sent;  // the last 2 s of frames, for replay
    TimePoint step_until{0};
    HandheldStep::Kind timed = HandheldStep::Kind::Wait;
    bool in_timed = false;
    std::mt19937 rng(1);
    serial::FrameDecoder decoder;
    std::string shown;
    TimePoint last_lcd = clock.now();
    bool vehicle_gone_shown = false;
    TimePoint next = clock.now();
    bool quit = false;
    while (!quit && !ctx.shutdown->requested()) {
        const TimePoint now = clock.now();
        // Script: run steps until one takes time.
        if (in_timed && now >= step_until) {
            in_timed = false;
            if (timed == HandheldStep::Kind::Unplug) {
                pty = std::make_unique<hardware::PseudoTerminal>(o.device);
                std::cout << "plugged in again (" << pty->slave_path() << ")" << std::endl;
            }
            if (timed == HandheldStep::Kind::Reboot) {
                seq = 0;
                sent.clear();  // a replay after the reboot replays this boot's frames
                // 0 stays 0: a handheld that does not send a boot id keeps not sending one.
                if (boot_id != 0) {
                    boot_id = static_cast<std::uint8_t>(boot_id == 255 ? 1 : boot_id + 1);
                }
                std::cout << fmt::format("rebooted: boot id {}, count from 1", boot_id) << std::endl;
            }
        }
        while (!in_timed) {
            const auto step = queue.pop();
            if (!step) {
                break;
            }
            switch (step->kind) {
                case HandheldStep::Kind::Press: held |= step->buttons; break;
                case HandheldStep::Kind::Release: held = static_cast<std::uint16_t>(held & ~step->buttons); break;
                case HandheldStep::Kind::Corrupt: corrupt_left += step->count; break;
                case HandheldStep::Kind::Replay: replay_left += step->count; break;
                case HandheldStep::Kind::Quit: quit = true; break;
                case HandheldStep::Kind::Unplug:
                    pty.reset();
                    std::cout << "unplugged" << std::endl;
                    [[fallthrough]];
                case HandheldStep::Kind::Wait:
                case HandheldStep::Kind::Silent:
                case HandheldStep::Kind::Reboot:
                    in_timed = true;
                    timed = step->kind;
                    step_until = now + from_seconds(step->seconds);
                    if (step->kind == HandheldStep::Kind::Silent) {
                        std::cout << fmt::format("silent for {:.1f} s", step->seconds) << std::endl;
                    } else if (step->kind == HandheldStep::Kind::Reboot) {
                        std::cout << fmt::format("off for {:.1f} s (reboot)", step->seconds) << std::endl;
                    }
                    break;
            }
            if (quit) {
                break;
            }
        }
        if (quit) {
            break;
        }
        if (now >= next) {
            next = std::max(next + period, now);
            ++seq;  // counts packets sent, heard or not: the gateway measures loss from the gaps
            std::uint16_t buttons = held;
            for (int b = 0; b < 16; ++b) {
                if (key_until[static_cast<std::size_t>(b)] > now) {
                    buttons = static_cast<std::uint16_t>(buttons | (1U << b));
                }
            }
            const bool on_air = pty && !(in_timed && (timed == HandheldStep::Kind::Silent || timed == HandheldStep::Kind::Reboot));
            if (on_air) {
                auto bytes = serial::encode_frame(serial::to_frame(
                    serial::ButtonsMsg{buttons, static_cast<std::int8_t>(o.rssi_dbm), boot_id}, seq));
                sent.push_back(bytes);
                if (sent.size() > static_cast<std::size_t>(2 * o.rate_hz)) {
                    sent.pop_front();
                }
                if (replay_left > 0) {
                    // Someone re-sends what was on the air 2 s ago: old sequence numbers.
                    --replay_left;
                    bytes = sent.front();
                    sent.push_back(sent.front());
                    sent.pop_front();
                } else if (corrupt_left > 0) {
                    --corrupt_left;
                    const auto at = std::uniform_int_distribution<std::size_t>(0, bytes.size() - 2)(rng);
                    bytes[at] ^= static_cast<std::uint8_t>(1U << std::uniform_int_distribution<int>(0, 7)(rng));
                }
                try {
                    pty->write_all(bytes);
                } catch (const hardware::HardwareError&) {
                    // Nobody is reading (gateway stopped): the radio transmits into the air.
                }
            }
        }
        if (keys) {
            pollfd pfd{STDIN_FILENO, POLLIN, 0};
            if (poll(&pfd, 1, 0) > 0) {
                char buf[32];
                const ssize_t n = read(STDIN_FILENO, buf, sizeof(buf));
                for (ssize_t i = 0; i < n; ++i) {
                    if (buf[i] == 27) {
                        quit = true;
                    }
                    const std::uint16_t b = key_button(buf[i], mapping);
                    for (int k = 0; k < 16; ++k) {
                        if ((b >> k & 1U) != 0) {
                            key_until[static_cast<std::size_t>(k)] = now + std::chrono::milliseconds(300);
                        }
                    }
                }
            }
        }
        const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next - clock.now());
        std::array<std::uint8_t, 256> buf;
        const auto timeout = std::max(std::chrono::milliseconds(1), std::min(wait, std::chrono::milliseconds(20)));
        if (!pty) {
            std::this_thread::sleep_for(timeout);
            continue;
        }
        const std::size_t got = pty->read_some(buf, timeout);
        decoder.feed(std::span(buf).first(got), [&](const serial::Frame& f) {
            const auto lcd = serial::parse_as<serial::LcdTextMsg>(f);
            if (!lcd) {
                return;
            }
            const std::string text = "|" + lcd->line1 + "|" + lcd->line2 + "|";
            last_lcd = clock.now();
            vehicle_gone_shown = false;
            if (text != shown) {
                shown = text;
                std::cout << "lcd " << text << fmt::format(" armed={} handheld_in_control={} failsafe={} notice={}", lcd->flags & 1,
                                                           lcd->flags >> 1 & 1, lcd->flags >> 2 & 1, lcd->flags >> 3 & 1)
                          << std::endl;
            }
        });
        // PROTOCOL.md: no LCD frame for 2 s and the handheld says the vehicle is not answering.
        if (!vehicle_gone_shown && clock.now() - last_lcd > std::chrono::seconds(2)) {
            vehicle_gone_shown = true;
            shown.clear();
            std::cout << "lcd |NO VEHICLE      |not answering   | armed=0 handheld_in_control=0 failsafe=0 notice=0" << std::endl;
        }
    }
    if (reader_done) {
        std::cout << "script ended\n";
    }
    std::cout << "handheld off" << std::endl;
    return 0;
}

}  // namespace

void add_handheld(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<HandheldOptions>();
    auto* cmd = app.add_subcommand("handheld", "play the handheld radio controller on a pseudo-terminal (for tritonz-gateway)");
    cmd->add_option("--device", o->device, "the path to create, a link to the pty (give it to tritonz-gateway --device)")
        ->required();
    cmd->add_option("--script", o->script, "commands from this file, or - for standard input (default: keys)");
    cmd->add_option("--config", o->config, "the gateway config whose button map names the buttons")->check(CLI::ExistingFile);
    cmd->add_option("--rate", o->rate_hz, "button frames per second")->check(checks::in_range(1.0, 200.0));
    cmd->add_option("--rssi", o->rssi_dbm, "the RSSI reported with each packet, dBm")->check(checks::in_range(-127, 0));
    cmd->add_option("--boot-id", o->boot_id, "the boot id sent with each packet, 1-255 (0: none, as an older handheld; default random)")
        ->check(checks::in_range(0, 255));
    cmd->callback([&ctx, o] { ctx.exit_code = run_handheld(ctx, *o); });
}

}  // namespace tritonz::cli
