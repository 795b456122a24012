// tritonz-bench gateway: a handheld button press to the ESC pulse it causes, through the whole
// chain a vehicle built like the paper's runs: the radio bridge's serial port (a pty) ->
// tritonz-gateway -> DDS -> tritonz-propulsion (mcu backend) -> the I/O board's serial port (a
// second pty). The bench plays both the handheld and the board, so both ends are stamped on one
// clock. Baseline in the same run, turn about: the same two pty hops with a minimal in-process
// relay (decode the button frame, send a Thrusters frame), i.e. the serial link alone.
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include "bench_support.hpp"
#include "tritonz/common/serial_protocol.hpp"
#include "tritonz/hardware/serial_port.hpp"

namespace tritonz::bench {

namespace {

using Steady = std::chrono::steady_clock;
using namespace std::chrono_literals;
constexpr std::uint16_t kForward = 1U << 0;  // the shipped button map
constexpr std::uint16_t kArm = 1U << 8;

// One handheld-and-board pair of ptys, and what has been seen at the board end.
class Rig {
public:
    Rig(const std::string& dir, const std::string& name)
        : radio_(dir + "/" + name + "-radio"), board_(dir + "/" + name + "-board") {}
    hardware::PseudoTerminal& radio() { return radio_; }
    hardware::PseudoTerminal& board() { return board_; }

    void press(std::uint16_t buttons) {
        buttons_ = buttons;
        send_buttons();
    }
    // Keeps the handheld sending at 20 Hz and reads both ends until `done` or the deadline; the
    // time the board end first satisfied `done`.
    std::optional<Steady::time_point> pump(const std::function<bool()>& done, Steady::duration limit) {
        const auto deadline = Steady::now() + limit;
        while (Steady::now() < deadline) {
            if (Steady::now() >= next_send_) {
                send_buttons();
            }
            pollfd fds[2] = {{board_.fd(), POLLIN, 0}, {radio_.fd(), POLLIN, 0}};
            const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(std::min(next_send_, deadline) - Steady::now());
            ::poll(fds, 2, static_cast<int>(std::max<long>(0, wait.count())));
            std::array<std::uint8_t, 512> buf;
            if ((fds[0].revents & POLLIN) != 0) {
                const auto at = Steady::now();
                const std::size_t n = board_.read_some(buf, 0ms);
                board_decoder_.feed(std::span(buf).first(n), [&](const serial::Frame& f) {
                    if (const auto t = serial::parse_as<serial::ThrustersMsg>(f)) {
                        h_port_us_ = t->pulse_us[0];
                    }
                });
                if (done()) {
                    return at;
                }
            }
            if ((fds[1].revents & POLLIN) != 0) {
                const std::size_t n = radio_.read_some(buf, 0ms);
                radio_decoder_.feed(std::span(buf).first(n), [&](const serial::Frame& f) {
                    if (const auto l = serial::parse_as<serial::LcdTextMsg>(f)) {
                        armed_ = (l->flags & 1) != 0;
                    }
                });
            }
            if (done()) {
                return Steady::now();
            }
        }
        return std::nullopt;
    }
    std::uint16_t h_port_us() const { return h_port_us_; }
    bool armed() const { return armed_; }

private:
    void send_buttons() {
        try {
            radio_.write_all(serial::encode_frame(serial::to_frame(serial::ButtonsMsg{buttons_, -50, 0}, ++seq_)));
        } catch (const hardware::HardwareError&) {
        }
        next_send_ = Steady::now() + 50ms;
    }
    hardware::PseudoTerminal radio_, board_;
    serial::FrameDecoder board_decoder_, radio_decoder_;
    std::uint16_t buttons_ = 0, seq_ = 0, h_port_us_ = 0;
    bool armed_ = false;
    Steady::time_point next_send_{};
};

// The baseline's relay: what the gateway and propulsion do, minus everything but the serial I/O.
void relay(const std::string& radio, const std::string& board, const std::atomic<bool>& stop) {
    hardware::SerialPort in(radio, 115200), out(board, 115200);
    serial::FrameDecoder d;
    std::uint16_t seq = 0;
    std::array<std::uint8_t, 512> buf;
    while (!stop) {
        const std::size_t n = in.read_some(buf, 20ms);
        d.feed(std::span(buf).first(n), [&](const serial::Frame& f) {
            if (const auto b = serial::parse_as<serial::ButtonsMsg>(f)) {
                serial::ThrustersMsg m;
                m.count = 6;
                m.pulse_us = {static_cast<std::uint16_t>((b->buttons & kForward) != 0 ? 1532 : 1500), 1500, 1500, 1500, 1500, 1500, 0, 0};
                out.write_all(serial::encode_frame(serial::to_frame(m, ++seq)));
            }
        });
    }
}

std::string read_file(const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace

int run_gateway_bench(int samples, const std::string& gateway, const std::string& propulsion, const std::string& deploy) {
    const std::string dir = fmt::format("/tmp/tritonz-bench-gateway-{}", getpid());
    std::filesystem::create_directories(dir);
    const std::string vehicle = fmt::format("benchgw{}", getpid());
    setenv("TRITONZ_VEHICLE", vehicle.c_str(), 1);
    Rig path(dir, "path"), base(dir, "base");
    std::string config = read_file(deploy + "/config/propulsion.yaml");
    config = std::regex_replace(config, std::regex("  device: /dev/ttyACM0"), "  device: " + path.board().link());
    config = std::regex_replace(config, std::regex("frame_file: frame.yaml"), "frame_file: " + deploy + "/config/frame.yaml");
    // The slew limit is a deliberate ramp (full thrust in 0.25 s), not a delay: with it on, a press
    // landing just after a control cycle shows at the board only at the next one, 20 ms later.
    config = std::regex_replace(config, std::regex("slew_per_s: [0-9.]+"), "slew_per_s: 0");
    std::ofstream(dir + "/propulsion.yaml") << config;
    const std::string log = dir + "/services.log";
    const pid_t prop = spawn({propulsion, "--config", dir + "/propulsion.yaml", "--backend", "mcu"}, log);
    const pid_t gate = spawn({gateway, "--device", path.radio().link()}, log);
    std::atomic<bool> stop_relay{false};
    std::thread relay_thread(relay, base.radio().link(), base.board().link(), std::cref(stop_relay));
    int rc = 0;
    try {
        // Up: propulsion's neutral frames reach the board; then the handheld arms it.
        if (!path.pump([&] { return path.h_port_us() == 1500; }, 10s)) {
            throw std::runtime_error("no Thrusters frame from tritonz-propulsion within 10 s (log: " + log + ")");
        }
        // The gateway hears the handheld first; on a loaded machine propulsion may not have
        // discovered the gateway yet when the first arm press goes out, so up to three presses.
        path.pump([] { return false; }, 1500ms);
        for (int attempt = 0; attempt < 3 && !path.armed(); ++attempt) {
            path.press(kArm);
            path.pump([] { return false; }, 200ms);
            path.press(0);
            path.pump([&] { return path.armed(); }, 4s);
        }
        if (!path.armed()) {
            throw std::runtime_error("the handheld could not arm propulsion through the gateway in three presses (log: " + log + ")");
        }
        std::mt19937 rng(3);
        std::vector<double> through, alone;
        std::size_t lost_through = 0, lost_alone = 0;
        const auto one = [&](Rig& rig, std::vector<double>& out, std::size_t& lost) {
            rig.press(0);
            rig.pump([&] { return rig.h_port_us() == 1500; }, 2s);
            // Off the 20 Hz grid: a press lands anywhere between two regular frames.
            rig.pump([] { return false; }, std::chrono::milliseconds(std::uniform_int_distribution<int>(5, 45)(rng)));
            const auto t0 = Steady::now();
            rig.press(kForward);
            const auto t1 = rig.pump([&] { return rig.h_port_us() > 1500; }, 1s);
            if (t1) {
                out.push_back(std::chrono::duration<double, std::micro>(*t1 - t0).count());
            } else {
                ++lost;
            }
        };
        for (int i = 0; i < samples; ++i) {
            one(path, through, lost_through);
            one(base, alone, lost_alone);
        }
        path.press(0);
        const Stats t = summarise(through, lost_through), a = summarise(alone, lost_alone);
        const double added99 = (t.p99 - a.p99) / 1000.0;
        std::cout << fmt::format("button press to ESC pulse, {} presses each, turn about (propulsion's slew ramp off):\n", samples);
        std::cout << fmt::format("  the serial link alone (2 pty hops, in-process relay)   p50 {:7.0f} us  p99 {:7.0f} us  lost {}\n",
                                 a.p50, a.p99, a.lost);
        std::cout << fmt::format("  through tritonz-gateway, DDS and tritonz-propulsion      p50 {:7.0f} us  p99 {:7.0f} us  lost {}\n",
                                 t.p50, t.p99, t.lost);
        std::cout << fmt::format("  added on top of the serial link: p50 {:.2f} ms, p99 {:.2f} ms (target < 2 ms at p99; the paper's handheld: 2-3 s)\n",
                                 (t.p50 - a.p50) / 1000.0, added99);
        if (t.lost > 0 || added99 >= 2.0) {
            std::cout << "gateway bench: target missed\n";
            rc = 3;
        }
    } catch (const std::exception& e) {
        std::cerr << "tritonz-bench gateway: " << e.what() << "\n";
        rc = 1;
    }
    stop_relay = true;
    relay_thread.join();
    stop(gate);
    stop(prop);
    if (rc != 1) {
        std::filesystem::remove_all(dir);
    }
    return rc;
}

}  // namespace tritonz::bench
