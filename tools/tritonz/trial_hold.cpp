// tritonz trial depth | heading: the holds' step trials against whatever vehicle is in the data
// space. Arm, hold (1.0 m, or the heading of the moment), step (1.5 m, or 90 degrees clockwise),
// back; the target from propulsion/status, the measured value from sensing; print the table,
// write CSV and PNG. On the simulator the trial resets the vehicle and sets the scenario first.
#include <atomic>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <numbers>
#include <thread>

#include "cli_main.hpp"
#include "hold_trial.hpp"
#include "trial_plot.hpp"
#include "trial_support.hpp"
#include "vehicle_modes.hpp"
#include "tritonz/runtime/latest.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::cli {

namespace {

struct HoldTrialOptions {
    bool depth = true;  // else heading
    bool waves = false;
    double first = 1.0;    // m; heading: unused (the heading of the moment)
    double step = 0.5;     // m, or degrees clockwise
    double hold_s = 10;    // held at the first target before the step, once settled
    double step_s = 20;    // each step's run: settling, then the 5 s the hold is measured over
    double settle_timeout_s = 60;
    std::string out_dir = "trial-results";
};

// The targets (#24), checked on what the trial measured.
struct Targets {
    double overshoot;  // percent of the step (depth), or degrees (heading)
    double settle_s;
    double band;       // the settling band
    double held;       // the largest error while held
};
constexpr Targets kDepthTargets{10.0, 6.0, 0.05, 0.03};
constexpr Targets kHeadingTargets{5.0, 4.0, 2.0, 3.0};

// A step of `lo` to `hi` either way: no step at all is no trial.
CLI::Validator step_size(double lo, double hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
            const auto v = parse_finite(text);
            return v && std::abs(*v) >= lo && std::abs(*v) <= hi
                       ? std::string()
                       : fmt::format("must be {:g} to {:g} either way (+ or -), not '{}'", lo, hi, text);
        },
        "");
}

double degrees(double rad) { return std::fmod(rad * 180 / std::numbers::pi + 360.0, 360.0); }

int run_hold_trial(Context& ctx, const HoldTrialOptions& o) {
    const char* what = o.depth ? "depth" : "heading";
    const std::string unit = o.depth ? "m" : "deg";
    const Targets targets = o.depth ? kDepthTargets : kHeadingTargets;
    Participant p(ctx.dds);
    PilotClient pilot(p, msg::PILOT_SOURCE_AUTOPILOT, "tritonz-trial");
    const PropulsionView& view = pilot.propulsion();
    std::mutex m;
    std::vector<HoldTrialSample> samples;
    std::optional<double> measured;  // the latest reading: metres, or degrees
    bool recording = false;
    const auto on_reading = [&](double value, bool valid, std::uint64_t stamp_ns) {
        std::lock_guard lock(m);
        if (!valid) {
            measured.reset();
            return;
        }
        measured = value;
        const auto s = view.status();
        const auto target = !s ? std::optional<double>() : o.depth ? s->depth_target_m() : s->heading_target_rad();
        const bool held = s && (o.depth ? holds_depth(s->mode()) : holds_heading(s->mode()));
        if (recording && held && target) {
            samples.push_back({static_cast<double>(stamp_ns) * 1e-9, o.depth ? *target : degrees(*target), value});
        }
    };
    auto depth_reader = p.make_reader(topics::sensing_depth, [&](const msg::Depth& d) {
        if (o.depth) {
            on_reading(d.depth_m(), d.valid(), d.hdr().stamp_ns());
        }
    });
    auto attitude_reader = p.make_reader(topics::sensing_attitude, [&](const msg::Attitude& a) {
        if (!o.depth) {
            on_reading(degrees(a.heading_rad()), a.valid(), a.hdr().stamp_ns());
        }
    });
    auto control = p.make_writer(topics::sim_control);
    Latest<msg::VehicleState> truth(p, topics::sim_ground_truth);
    const auto found = [&] {
        std::lock_guard lock(m);
        return measured.has_value() && view.status().has_value();
    };
    if (!wait_for_vehicle(ctx, found)) {
        return fail(ctx, fmt::format("no vehicle: no {} within 5 s on vehicle '{}'",
                                     !view.status() ? "propulsion/status"
                                     : o.depth      ? "valid sensing/depth"
                                                    : "valid sensing/attitude",
                                     ctx.dds.vehicle));
    }
    // Where a simulator runs, the trial leaves it in the water it found.
    std::string scenario_found;
    for (int i = 0; control.matched_readers() > 0 && i < 20 && !truth.value(); ++i) {
        ctx.shutdown->wait_for(std::chrono::milliseconds(50));
    }
    if (const auto t = truth.value()) {
        scenario_found = t->scenario().to_string();
    }
    const bool simulated = set_up_water(control, o.waves);

    // Centred input all along: the holds act on it, and its loss is the failsafe.
    std::atomic<bool> sending{true};
    std::thread sender([&] {
        msg::PilotCommand cmd;
        cmd.gain(1.0f);
        while (sending && !ctx.shutdown->requested()) {
            pilot.send(cmd);
            ctx.shutdown->wait_for(std::chrono::milliseconds(50));
        }
    });
    const auto stop_sending = [&] {
        sending = false;
        sender.join();
    };
    const auto stop = [&] { return ctx.shutdown->requested(); };
    ctx.shutdown->wait_for(std::chrono::milliseconds(600));
    if (const auto s = view.status(); s && outranked_by(*s, pilot.strength())) {
        stop_sending();
        return fail(ctx, fmt::format("trial cannot start: {}; the trial drives at strength {} (stop that pilot first)",
                                     *outranked_by(*s, pilot.strength()), pilot.strength()));
    }
    // MANUAL first: arming in a hold mode engages it where the vehicle is, a target the trial
    // never asked for.
    if (const auto manual = pilot.set_mode(msg::VEHICLE_MODE_MANUAL, std::chrono::seconds(3), ctx.shutdown); !manual.ok()) {
        stop_sending();
        return fail(ctx, "trial cannot start: mode manual " + manual.message);
    }
    const auto armed = pilot.arm(std::chrono::seconds(3), ctx.shutdown);
    if (!armed.ok()) {
        stop_sending();
        return fail(ctx, "trial cannot start: arm " + armed.message);
    }
    const auto set_target = [&](double target) {
        PilotRequest r{msg::ARM_ACTION_SET_MODE, o.depth ? msg::VEHICLE_MODE_DEPTH_HOLD : msg::VEHICLE_MODE_HEADING_HOLD};
        (o.depth ? r.depth_target_m : r.heading_target_rad) = o.depth ? target : target * std::numbers::pi / 180;
        return pilot.request(r, std::chrono::seconds(3), stop);
    };
    double first = o.first;
    if (!o.depth) {
        std::lock_guard lock(m);
        if (!measured) {
            stop_sending();
            return fail(ctx, "trial cannot start: no valid heading from sensing/attitude");
        }
        first = std::round(*measured);
    }
    const double second = o.depth ? first + o.step : std::fmod(first + o.step + 360.0, 360.0);
    std::cout << fmt::format("{} trial{}: hold {:g} {}, step to {:g} {} and back{}\n", what, o.waves ? " (waves)" : " (still water)",
                             first, unit, second, unit, simulated ? ", on the simulator" : "");
    std::optional<std::string> problem;
    const auto sleep_for = [&](double seconds) {
        const auto end = std::chrono::steady_clock::now() + from_seconds(seconds);
        while (std::chrono::steady_clock::now() < end && !ctx.shutdown->requested() && !problem) {
            ctx.shutdown->wait_for(std::chrono::milliseconds(100));
            if (const auto s = view.status(); !s || !s->armed()) {
                problem = "the vehicle disarmed during the trial";
            } else if (const auto stronger = outranked_by(*s, pilot.strength())) {
                problem = "outranked: " + *stronger;
            } else if (s->mode() == msg::VEHICLE_MODE_MANUAL) {
                problem = "the hold dropped to MANUAL: " + s->last_event().detail().to_string();
            }
        }
    };
    if (const auto r = set_target(first); !r.ok()) {
        problem = fmt::format("{} hold at {:g} {}: {}", what, first, unit, r.message);
    } else {
        std::lock_guard lock(m);
        recording = true;  // from the trial's own first target on
    }
    // Settled at the first target: within the band for 3 s, then held for hold_s.
    const auto settle_end = std::chrono::steady_clock::now() + from_seconds(o.settle_timeout_s);
    while (!problem && !ctx.shutdown->requested()) {
        sleep_for(0.5);
        std::lock_guard lock(m);
        const auto r = analyze_hold_trial(samples, targets.band, !o.depth);
        if (!r.phases.empty() && r.phases.back().settle_s &&
            r.phases.back().end_s - r.phases.back().start_s - *r.phases.back().settle_s >= 3.0) {
            break;
        }
        if (std::chrono::steady_clock::now() > settle_end) {
            problem = fmt::format("not within {:g} {} of {:g} {} after {:g} s", targets.band, unit, first, unit, o.settle_timeout_s);
        }
    }
    sleep_for(o.hold_s);
    for (const double target : {second, first}) {
        if (problem || ctx.shutdown->requested()) {
            break;
        }
        if (const auto r = set_target(target); !r.ok()) {
            problem = fmt::format("step to {:g} {}: {}", target, unit, r.message);
            break;
        }
        sleep_for(o.step_s);
    }
    std::vector<HoldTrialSample> series;
    {
        std::lock_guard lock(m);
        recording = false;
        series = samples;
    }
    pilot.set_mode(msg::VEHICLE_MODE_MANUAL, std::chrono::seconds(3), ctx.shutdown);
    const auto disarmed = pilot.disarm(std::chrono::seconds(3), ctx.shutdown);
    stop_sending();
    if (simulated && !scenario_found.empty() && scenario_found != (o.waves ? "waves" : "still")) {
        set_scenario(control, scenario_found);
        std::cout << "simulator back to scenario '" << scenario_found << "'\n";
    }
    if (!disarmed.ok()) {
        std::cerr << "tritonz: warning: disarm after the trial: " << disarmed.message << "\n";
    }

    const auto r = analyze_hold_trial(series, targets.band, !o.depth);
    const double scale = o.depth ? 100.0 : 1.0;  // the table in cm, or degrees
    const std::string shown = o.depth ? "cm" : "deg";
    std::vector<std::string> missed;
    std::vector<std::string> limited;  // settling the vehicle's rate cannot give within the target
    std::cout << "\n"
              << fmt::format("{:<18} {:>18} {:>18} {:>22} {:>16}\n", "phase", "overshoot",
                             fmt::format("settled ({:g} {})", targets.band * scale, shown), "fastest rate, bound",
                             fmt::format("held, last 5 s"));
    for (std::size_t i = 0; i < r.phases.size(); ++i) {
        const auto& ph = r.phases[i];
        const std::string name = i == 0 ? fmt::format("hold {:g} {}", ph.to, unit) : fmt::format("{:g} -> {:g} {}", ph.from, ph.to, unit);
        const std::string overshoot = i == 0 ? "-" : o.depth ? fmt::format("{:.1f} cm ({:.1f} %)", ph.overshoot * 100, ph.overshoot_percent)
                                                             : fmt::format("{:.1f} deg", ph.overshoot);
        const double bound = rate_bound_s(ph, targets.band);
        std::cout << fmt::format("{:<18} {:>18} {:>18} {:>22} {:>16}\n", name, overshoot,
                                 ph.settle_s ? fmt::format("{:.1f} s", *ph.settle_s) : "never",
                                 i == 0 ? "-" : fmt::format("{:.1f} {}/s, {:.1f} s", ph.peak_rate * scale, shown, bound),
                                 ph.held_max_error ? fmt::format("{:.1f} {}", *ph.held_max_error * scale, shown) : "-");
        if (i > 0) {
            if ((o.depth ? ph.overshoot_percent : ph.overshoot) > targets.overshoot) {
                missed.push_back(name + ": overshoot");
            }
            if (!ph.settle_s || *ph.settle_s > settling_allowed_s(ph, targets.band, targets.settle_s)) {
                missed.push_back(name + ": settling");
            } else if (*ph.settle_s > targets.settle_s) {
                limited.push_back(fmt::format("{}: {:.1f} s, the vehicle's fastest {:.1f} {}/s allows no less than {:.1f} s", name,
                                              *ph.settle_s, ph.peak_rate * scale, shown, bound));
            }
        }
        if (!ph.held_max_error || *ph.held_max_error > targets.held) {
            missed.push_back(name + ": held");
        }
    }
    std::cout << (o.depth ? "targets: overshoot <= 10 % of the step, settled within 5 cm in <= 6 s, held within 3 cm\n"
                          : "targets: overshoot <= 5 deg, settled within 2 deg in <= 4 s, held within 3 deg\n");
    for (const auto& l : limited) {
        std::cout << "settling limited by the vehicle, " << l << "\n";
    }
    std::filesystem::create_directories(o.out_dir);
    const std::string stem = o.out_dir + "/trial-" + what + (o.waves ? "-waves-" : "-still-") + trial_file_stamp();
    write_hold_trial_csv(stem + ".csv", series, unit);
    write_hold_trial_png(stem + ".png", series,
                         fmt::format("TritonZ {} trial{}{}", what, o.waves ? ", waves" : ", still water", simulated ? ", simulator" : ", vehicle"),
                         problem            ? "stopped: " + *problem
                         : !missed.empty()  ? "missed: " + missed.front()
                         : limited.empty()  ? "every target met"
                                            : "every target met, settling as fast as the vehicle moves",
                         unit, !o.depth);
    std::cout << "samples: " << stem << ".csv\nplot:    " << stem << ".png\n";
    if (problem) {
        return fail(ctx, "trial stopped: " + *problem);
    }
    if (r.phases.size() < 3) {
        return fail(ctx, "trial interrupted before both steps");
    }
    if (!missed.empty()) {
        std::string all;
        for (const auto& x : missed) {
            all += (all.empty() ? "" : "; ") + x;
        }
        return fail(ctx, "targets missed: " + all);
    }
    std::cout << (limited.empty() ? "every target met\n" : "every target met, settling as fast as the vehicle moves\n");
    return 0;
}

}  // namespace

void add_trial_holds(CLI::App& trial, Context& ctx) {
    for (const bool depth : {true, false}) {
        auto o = std::make_shared<HoldTrialOptions>();
        o->depth = depth;
        if (!depth) {
            o->step = 90;
            o->hold_s = 8;
            o->step_s = 15;
        }
        auto* cmd = trial.add_subcommand(depth ? "depth" : "heading",
                                         depth ? "depth hold: 1.0 m, step to 1.5 m and back, with CSV and PNG"
                                               : "heading hold: the heading of the moment, step 90 degrees and back, with CSV and PNG");
        cmd->add_flag("--waves", o->waves, "the wave scenario");
        if (depth) {
            cmd->add_option("--depth", o->first, "the first target, metres")->check(checks::in_range(0.2, 100.0))->capture_default_str();
            cmd->add_option("--step", o->step, "the step, metres (+ down), 0.1 to 10 either way")
                ->check(step_size(0.1, 10.0))
                ->capture_default_str();
        } else {
            // Up to 170: at 180 either way round is the short way, and noise picks.
            cmd->add_option("--step", o->step, "the step, degrees (+ clockwise), 10 to 170 either way")
                ->check(step_size(10.0, 170.0))
                ->capture_default_str();
        }
        cmd->add_option("--hold", o->hold_s, "seconds held at the first target once settled")->check(checks::in_range(1.0, 600.0))->capture_default_str();
        cmd->add_option("--step-time", o->step_s, "seconds of each step")->check(checks::in_range(2.0, 600.0))->capture_default_str();
        cmd->add_option("--out", o->out_dir, "folder for the CSV and PNG")->capture_default_str();
        cmd->callback([&ctx, o] { ctx.exit_code = run_hold_trial(ctx, *o); });
    }
}

}  // namespace tritonz::cli
