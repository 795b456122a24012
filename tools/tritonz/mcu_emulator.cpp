// tritonz mcu-emulator: plays the I/O board (the paper's Arduino Mega) on a pseudo-terminal, as
// gateway/PROTOCOL.md specifies it: applies the Thrusters and Servo frames it is sent, goes
// neutral when Thrusters frames stop for 0.5 s, reports what it drives (Applied, 10 Hz), a
// heartbeat (10 Hz) and scripted sensor readings (Sensors, 1 Hz). --record writes every change
// of its outputs with CLOCK_MONOTONIC stamps, for tests and benchmarks.
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "context.hpp"
#include "mcu_board.hpp"
#include "tritonz/common/clock.hpp"
#include "tritonz/hardware/serial_port.hpp"

namespace tritonz::cli {

namespace {

struct McuOptions {
    std::string device;
    std::string record;
    double temperature_c = 21.5, humidity_pct = 45, battery_v = 12.4, current_a = 2.5;
    bool leak = false;
    bool one_way = false;
};

// Sensor values, changed from standard input while the board runs ("set leak 1").
class SensorScript {
public:
    explicit SensorScript(const McuOptions& o)
        : values_{o.temperature_c, o.humidity_pct, o.battery_v, o.current_a, o.leak ? 1.0 : 0.0, 1.0} {}
    // "set NAME VALUE"; false with a reason for anything else.
    bool apply(const std::string& line, std::string& error) {
        std::istringstream in(line.substr(0, line.find('#')));
        std::string verb, name, value;
        if (!(in >> verb)) {
            return true;
        }
        if (verb == "quit") {
            quit_ = true;
            return true;
        }
        static const std::vector<std::string> names{"temperature", "humidity", "battery", "current", "leak", "dht"};
        in >> name >> value;
        const auto slot = std::find(names.begin(), names.end(), name);
        if (verb != "set" || value.empty() || slot == names.end()) {
            error = "expected 'set temperature|humidity|battery|current|leak|dht VALUE' or 'quit'";
            return false;
        }
        double v = 0;
        if (name == "dht") {
            if (value != "ok" && value != "fail") {
                error = "set dht ok|fail";
                return false;
            }
            v = value == "ok" ? 1 : 0;
        } else {
            try {
                v = std::stod(value);
            } catch (const std::exception&) {
                error = "'" + value + "' is not a number";
                return false;
            }
        }
        std::lock_guard lock(mutex_);
        values_[static_cast<std::size_t>(slot - names.begin())] = v;
        return true;
    }
    serial::SensorsMsg message() const {
        std::lock_guard lock(mutex_);
        serial::SensorsMsg m;
        m.temperature_dc = static_cast<std::int16_t>(values_[0] * 10);
        m.humidity_dpct = static_cast<std::uint16_t>(values_[1] * 10);
        m.battery_mv = static_cast<std::uint16_t>(values_[2] * 1000);
        m.current_ma = static_cast<std::int16_t>(values_[3] * 1000);
        m.leak_wet = values_[4] != 0 ? 1 : 0;
        m.valid = static_cast<std::uint8_t>((values_[5] != 0 ? 1 : 0) | 2 | 4);
        return m;
    }
    bool quit() const { return quit_; }

private:
    mutable std::mutex mutex_;
    std::array<double, 6> values_;
    std::atomic<bool> quit_{false};
};

std::string pulses(const serial::ThrustersMsg& m) {
    std::string s;
    for (std::size_t i = 0; i < m.count; ++i) {
        s += fmt::format("{}{}", i ? " " : "", m.pulse_us[i]);
    }
    return s;
}

int run_mcu_emulator(Context& ctx, const McuOptions& o) {
    SensorScript sensors(o);
    std::thread reader([&sensors] {
        for (std::string line; std::getline(std::cin, line);) {
            std::string error;
            if (!sensors.apply(line, error)) {
                std::cerr << "tritonz mcu-emulator: " << error << " (line ignored)\n";
            }
        }
    });
    reader.detach();  // a blocked getline must not hold up the exit
    std::ofstream record;
    if (!o.record.empty()) {
        record.open(o.record);
        if (!record) {
            return fail(ctx, "cannot write " + o.record);
        }
        record << "monotonic_ns,reason,relays,pulse_us...,servo_us\n";
    }
    hardware::PseudoTerminal pty(o.device);
    std::cout << fmt::format("I/O board on {} ({}): neutral until the first Thrusters frame; neutral again {} ms after the last",
                             o.device, pty.slave_path(), serial::kBoardSilenceMs)
              << std::endl;
    SteadyClock clock;
    McuBoard board(o.one_way ? 1000 : 1500);
    serial::FrameDecoder decoder;
    std::uint16_t seq_hb = 0, seq_applied = 0, seq_sensors = 0;
    TimePoint next_report = clock.now(), next_sensors = clock.now();
    const TimePoint start = clock.now();
    McuBoard::Reason shown = board.reason();
    const auto write_record = [&](TimePoint now) {
        if (!record) {
            return;
        }
        const auto& out = board.outputs();
        record << now.count() << "," << static_cast<int>(board.reason()) << "," << static_cast<int>(out.relays);
        for (std::size_t i = 0; i < out.count; ++i) {
            record << "," << out.pulse_us[i];
        }
        record << "," << board.servo_us().value_or(0) << "\n" << std::flush;
    };
    const auto send = [&](auto msg, std::uint16_t& seq) {
        try {
            pty.write_all(serial::encode_frame(serial::to_frame(msg, ++seq)));
        } catch (const hardware::HardwareError&) {
            // Nobody has the port open: the board talks to an unplugged cable.
        }
    };
    std::array<std::uint8_t, 512> buf;
    while (!ctx.shutdown->requested() && !sensors.quit()) {
        const std::size_t got = pty.read_some(buf, std::chrono::milliseconds(5));
        decoder.feed(std::span(buf).first(got), [&](const serial::Frame& f) {
            const TimePoint now = clock.now();
            if (board.on_frame(f, now)) {
                write_record(now);
            }
        });
        const TimePoint now = clock.now();
        if (board.tick(now)) {
            write_record(now);
        }
        if (board.reason() != shown) {
            shown = board.reason();
            std::cout << fmt::format("board {:.3f} s: {}", to_seconds(now - start),
                                     shown == McuBoard::Reason::Following
                                         ? "following the Pi (" + pulses(board.outputs()) + ")"
                                         : fmt::format("NEUTRAL: no valid Thrusters frame for {:.3f} s",
                                                       to_seconds(now - board.last_thrusters().value_or(now))))
                      << std::endl;
        }
        if (now >= next_report) {
            send(serial::HeartbeatMsg{static_cast<std::uint32_t>((now - start).count() / 1000000),
                                      static_cast<std::uint8_t>(board.reason())},
                 seq_hb);
            send(board.applied(), seq_applied);
            next_report = now + std::chrono::milliseconds(100);
        }
        if (now >= next_sensors) {
            send(sensors.message(), seq_sensors);
            next_sensors = now + std::chrono::seconds(1);
        }
    }
    const auto& st = decoder.stats();
    std::cout << fmt::format("board off: {} Thrusters frames, {} old ones ignored, {} frames rejected", board.thruster_frames(),
                             board.old_frames(), st.rejected())
              << std::endl;
    return 0;
}

}  // namespace

void add_mcu_emulator(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<McuOptions>();
    auto* cmd = app.add_subcommand("mcu-emulator", "play the I/O board (ESCs, relays, servo, sensors) on a pseudo-terminal");
    cmd->add_option("--device", o->device, "the path to create, a link to the pty (the mcu backends' device)")->required();
    cmd->add_option("--record", o->record, "write every change of the board's outputs here (CSV, CLOCK_MONOTONIC ns)");
    cmd->add_option("--temperature", o->temperature_c, "DHT11 reading, degC")->check(checks::in_range(-40.0, 80.0));
    cmd->add_option("--humidity", o->humidity_pct, "DHT11 reading, % RH")->check(checks::in_range(0.0, 100.0));
    cmd->add_option("--battery", o->battery_v, "battery volts")->check(checks::in_range(0.0, 60.0));
    cmd->add_option("--current", o->current_a, "battery amps, + discharging")->check(checks::in_range(-30.0, 30.0));
    cmd->add_flag("--leak", o->leak, "the leak probe starts wet");
    cmd->add_flag("--one-way", o->one_way, "one-way ESCs with polarity relays: neutral is 1000 us (propulsion's mcu.relays)");
    cmd->footer("Standard input takes 'set temperature|humidity|battery|current|leak|dht VALUE' and 'quit'.");
    cmd->callback([&ctx, o] { ctx.exit_code = run_mcu_emulator(ctx, *o); });
}

}  // namespace tritonz::cli
