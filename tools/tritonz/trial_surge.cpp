// tritonz trial surge: the paper's motion trial (Table II) against whatever vehicle is in the data
// space: arm, full surge until 400 cm by ground truth, disarm, print the table, write CSV and PNG.
#include <atomic>
#include <cmath>
#include <thread>
#include <filesystem>
#include <iostream>
#include <mutex>

#include "cli_main.hpp"
#include "tritonz/runtime/pilot_client.hpp"
#include "trial_plot.hpp"
#include "trial_support.hpp"
#include "tritonz/common/surge_trial.hpp"

namespace tritonz::cli {

namespace {

struct TrialOptions {
    bool waves = false;
    double distance_m = 4.0;
    double timeout_s = 90.0;
    std::string out_dir = "trial-results";
    int number = 0;  // 0: as in the paper's Table II, 1 for still water, 4 for the wave-induced trial
};

int run_trial(Context& ctx, TrialOptions o) {
    if (o.number == 0) {
        o.number = o.waves ? 4 : 1;
    }
    Participant p(ctx.dds);
    PilotClient pilot(p, msg::PILOT_SOURCE_AUTOPILOT, "tritonz-trial");
    const PropulsionView& view = pilot.propulsion();
    std::mutex m;
    std::vector<TrialSample> samples;
    std::optional<msg::VehicleState> latest;
    std::optional<msg::VehicleState> start;
    bool recording = false;
    auto truth = p.make_reader(topics::sim_ground_truth, [&](const msg::VehicleState& s) {
        std::lock_guard lock(m);
        latest = s;
        if (recording) {
            if (!start) {
                start = s;
            }
            // Along the heading at the start, signed: drifting back (waves) counts against the run.
            const double h = start->heading_rad();
            const double d = (s.north_m() - start->north_m()) * std::cos(h) + (s.east_m() - start->east_m()) * std::sin(h);
            samples.push_back({s.time_s(), d, s.surge_mps()});
        }
    });
    auto control = p.make_writer(topics::sim_control);

    // Find the vehicle: ground truth and propulsion must both be there.
    const auto found = [&] {
        std::lock_guard lock(m);
        return latest.has_value() && view.status().has_value();
    };
    if (!wait_for_vehicle(ctx, found)) {
        return fail(ctx, std::string("no vehicle: ") + (view.status() ? "no sim/ground_truth" : "no propulsion/status") +
                             " on vehicle '" + ctx.dds.vehicle + "' within 5 s");
    }
    std::string scenario_found;
    {
        std::lock_guard lock(m);
        scenario_found = latest->scenario().to_string();
    }
    const bool simulated = set_up_water(control, o.waves);

    msg::PilotCommand cmd;
    cmd.gain(1.0f);
    std::atomic<bool> stop_sending{false};
    const auto send_for = [&](double seconds) {
        const auto end = std::chrono::steady_clock::now() + from_seconds(seconds);
        while (std::chrono::steady_clock::now() < end && !ctx.shutdown->requested() && !stop_sending) {
            pilot.send(cmd);
            ctx.shutdown->wait_for(std::chrono::milliseconds(50));
        }
    };
    // Centred input first: arming refuses anything else.
    send_for(0.6);
    // A stronger pilot (an idle teleop) would own the thrusters: the trial would arm and then
    // measure nothing for its whole timeout.
    const auto outranked = [&]() -> std::optional<std::string> {
        const auto s = view.status();
        return s ? outranked_by(*s, pilot.strength()) : std::nullopt;
    };
    if (const auto stronger = outranked()) {
        return fail(ctx, fmt::format("trial cannot start: {}; the trial drives at strength {} (stop that pilot first)", *stronger,
                                     pilot.strength()));
    }
    std::thread keepalive([&] { send_for(4.0); });  // pilot input stays live while the request is answered
    const auto armed = pilot.arm(std::chrono::seconds(3), ctx.shutdown);
    stop_sending = true;
    keepalive.join();
    if (!armed.ok()) {
        return fail(ctx, "trial cannot start: arm " + armed.message);
    }

    std::cout << "trial " << o.number << (o.waves ? " (wave-induced)" : " (still-water)") << ": full surge for "
              << o.distance_m * 100 << " cm" << (simulated ? " on the simulator" : "") << "\n";
    {
        std::lock_guard lock(m);
        recording = true;
    }
    cmd.surge(1.0f);
    const auto t_end = std::chrono::steady_clock::now() + from_seconds(o.timeout_s);
    double last_print = -1;
    bool done = false;
    std::optional<std::string> overridden;
    while (!done && std::chrono::steady_clock::now() < t_end && !ctx.shutdown->requested() && !(overridden = outranked())) {
        pilot.send(cmd);
        ctx.shutdown->wait_for(std::chrono::milliseconds(50));
        std::lock_guard lock(m);
        if (!samples.empty()) {
            const auto& s = samples.back();
            done = s.distance_m >= o.distance_m;
            const double t = s.time_s - samples.front().time_s;
            if (t - last_print >= 5.0 || done) {
                std::cout << fmt::format("  t = {:5.1f} s   distance {:6.1f} cm   velocity {:5.2f} cm/s\n", t,
                                         s.distance_m * 100, s.speed_mps * 100);
                std::cout.flush();
                last_print = t;
            }
        }
    }
    cmd.surge(0.0f);
    pilot.send(cmd);
    const auto disarmed = pilot.disarm(std::chrono::seconds(3), ctx.shutdown);
    std::vector<TrialSample> series;
    {
        std::lock_guard lock(m);
        recording = false;
        series = samples;
    }
    const std::string scenario_used = o.waves ? "waves" : "still";
    if (simulated && !scenario_found.empty() && scenario_found != scenario_used) {
        // Leave the simulator as the trial found it: a pilot flying next expects that water.
        set_scenario(control, scenario_found);
        std::cout << "simulator back to scenario '" << scenario_found << "'\n";
    }
    if (!disarmed.ok()) {
        std::cerr << "tritonz: warning: disarm after the trial: " << disarmed.message << "\n";
    }
    const auto r = analyze_surge_trial(series, o.distance_m);

    const std::string label = std::to_string(o.number) + (o.waves ? " (wave-induced trial)" : " (still-water)");
    std::cout << "\n"
              << fmt::format("{:<24} {:>13} {:>14} {:>23} {:>16} {:>21}\n", "Trial No.", "Distance (cm)", "Time Taken (s)",
                             "Average Velocity (cm/s)", "Top speed (cm/s)", "Time to top speed (s)")
              << fmt::format("{:<24} {:>13.0f} {:>14.1f} {:>23.2f} {:>16.2f} {:>21.1f}\n", label,
                             (r.completed ? o.distance_m : (series.empty() ? 0.0 : series.back().distance_m)) * 100,
                             r.time_s, r.average_speed_mps * 100, r.top_speed_mps * 100, r.time_to_top_speed_s)
              << "paper, Table II: still water 400 cm in 30-33 s (13-14 cm/s); with waves 39 s\n";

    std::filesystem::create_directories(o.out_dir);
    const std::string stem =
        o.out_dir + "/trial-" + std::to_string(o.number) + (o.waves ? "-waves-" : "-still-") + trial_file_stamp();
    write_trial_csv(stem + ".csv", series);
    write_trial_png(stem + ".png", series,
                    "TritonZ surge trial " + label + (simulated ? ", simulator" : ", vehicle"), r);
    std::cout << "samples: " << stem << ".csv\nplot:    " << stem << ".png\n";
    if (overridden) {
        return fail(ctx, "trial stopped: " + *overridden + " (outranked: the trial's commands were no longer followed)");
    }
    if (!r.completed) {
        return fail(ctx, fmt::format("the vehicle did not cover {:.0f} cm within {:.0f} s", o.distance_m * 100, o.timeout_s));
    }
    return 0;
}

}  // namespace

void add_trial(CLI::App& app, Context& ctx) {
    auto* trial = app.add_subcommand("trial", kTrialDescription);
    trial->require_subcommand(1);
    auto o = std::make_shared<TrialOptions>();
    auto* surge = trial->add_subcommand("surge", "full surge over 400 cm: the paper's Table II, with CSV and PNG");
    surge->add_flag("--waves", o->waves, "the wave scenario (trial 4)");
    surge->add_option("--distance", o->distance_m, "metres to cover")->check(checks::in_range(0.1, 100.0))->capture_default_str();
    surge->add_option("--timeout", o->timeout_s, "give up after this many seconds")->check(checks::in_range(1.0, 3600.0))->capture_default_str();
    surge->add_option("--out", o->out_dir, "folder for the CSV and PNG")->capture_default_str();
    surge->add_option("--number", o->number, "trial number, for the table and file names (default: 1, or 4 with --waves, as in the paper)")
        ->check(checks::in_range(1, 999));
    surge->callback([&ctx, o] { ctx.exit_code = run_trial(ctx, *o); });
    add_trial_holds(*trial, ctx);
}

}  // namespace tritonz::cli
