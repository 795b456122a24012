#include "simulator_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace tritonz::sim {

SimulatorNode::SimulatorNode(Participant& participant, Simulator& simulator, Clock& clock)
    : sim_(simulator),
      clock_(clock),
      efforts_(simulator.config().frame.thrusters.size(), 0.0),
      health_(participant, "simulator"),
      state_writer_(participant.make_writer(topics::sim_ground_truth)),
      sensors_writer_(participant.make_writer(topics::sim_sensors)),
      navigation_writer_(participant.make_writer(topics::sim_navigation)) {
    health_.yield_to_older(participant, "two simulators would interleave two worlds on sim/ground_truth");
    outputs_reader_ = participant.make_reader(
        topics::propulsion_thrusters, [this](const msg::ThrusterOutputs& o) { on_outputs(o); });
    control_reader_ = participant.make_reader(
        topics::sim_control, [this](const msg::SimControl& c) { on_control(c); });
    // The servo follows the pulse manipulation sends it, as propulsion/thrusters drive the ESCs.
    gripper_reader_ = participant.make_reader(topics::manipulation_state, [this](const msg::GripperState& g) {
        std::lock_guard lock(sim_mutex_);
        sim_.sensors().set_gripper_pulse(g.pwm_us());
    });
}

void SimulatorNode::on_control(const msg::SimControl& control) {
    std::lock_guard lock(sim_mutex_);
    const std::string scenario = control.scenario().to_string();
    if (!scenario.empty()) {
        // Names only, never paths: a request must not make the simulator read arbitrary files.
        if (scenario.find_first_of("/.") != std::string::npos) {
            spdlog::warn("sim/control: scenario '{}' refused; give a name from {}", scenario, sim_.config().scenario_dir);
        } else {
            try {
                sim_.set_disturbances(load_scenario_file(sim_.config().scenario_dir + "/" + scenario + ".yaml"), scenario);
                spdlog::info("scenario '{}' active", scenario);
            } catch (const ConfigError& e) {
                spdlog::warn("sim/control: scenario '{}' not loaded: {}", scenario, e.what());
            }
        }
    }
    auto& sensors = sim_.sensors();
    if (control.leak() != msg::SIM_LEAK_KEEP) {
        sensors.set_flooding(control.leak() == msg::SIM_LEAK_FLOODING);
        spdlog::info("hull {}", control.leak() == msg::SIM_LEAK_FLOODING ? "flooding: water is getting in" : "dry");
    }
    if (std::isfinite(control.battery_pct()) && control.battery_pct() > 0) {
        sensors.set_charge_pct(control.battery_pct());
        spdlog::info("battery set to {:.1f} %", sensors.charge_pct());
    }
    if (std::isfinite(control.gripper_object()) && control.gripper_object() != 0) {
        sensors.set_gripper_object(control.gripper_object());
        if (control.gripper_object() > 0) {
            spdlog::info("an object in the gripper's reach: the jaws meet it at {:.2f}", control.gripper_object());
        } else {
            spdlog::info("no object in the gripper's reach");
        }
    }
    if (control.reset()) {
        sim_.reset();
        spdlog::info("vehicle reset to the start pose");
    }
}

void SimulatorNode::on_outputs(const msg::ThrusterOutputs& outputs) {
    const auto& frame = sim_.config().frame;
    std::lock_guard lock(mutex_);
    std::fill(efforts_.begin(), efforts_.end(), 0.0);
    for (const auto& t : outputs.thrusters()) {
        const std::string name = t.name().to_string();
        const int i = frame.index_of(name);
        if (i < 0) {
            if (std::find(unknown_thrusters_.begin(), unknown_thrusters_.end(), name) == unknown_thrusters_.end()) {
                unknown_thrusters_.push_back(name);
                spdlog::warn("thruster '{}' in propulsion/thrusters is not in frame '{}'; ignored", name, frame.name);
            }
            continue;
        }
        efforts_[static_cast<std::size_t>(i)] = static_cast<double>(t.effort());
    }
    armed_ = outputs.armed();
    last_outputs_ = clock_.now();
    have_outputs_ = true;
}

std::vector<double> SimulatorNode::current_efforts(TimePoint now) {
    std::lock_guard lock(mutex_);
    const bool fresh = have_outputs_ && to_seconds(now - last_outputs_) <= sim_.config().output_timeout_s;
    if (!fresh || !armed_) {
        return std::vector<double>(efforts_.size(), 0.0);
    }
    return efforts_;
}

void SimulatorNode::run(const ShutdownSignal& shutdown, Heartbeat& heartbeat, double duration_s) {
    const auto& cfg = sim_.config();
    const Duration tick = from_seconds(1.0 / cfg.publish_rate_hz);
    const auto steps_per_tick = std::max<long>(1, std::lround(1.0 / cfg.publish_rate_hz / cfg.step_s));
    const TimePoint start = clock_.now();
    Ticker ticker(clock_, tick);
    health_.set(msg::HEALTH_OK, "running frame " + cfg.frame.name);
    spdlog::info("simulating frame '{}' ({} thrusters), ground truth at {} Hz", cfg.frame.name,
                 cfg.frame.thrusters.size(), cfg.publish_rate_hz);

    msg::VehicleState out;
    msg::SimSensors sensed;
    msg::SimNavigation navigation;
    const Duration sensors_period = std::chrono::milliseconds(50);  // 20 Hz
    TimePoint last_sensors{0};
    while (!shutdown.requested()) {
        heartbeat.beat();
        if (const auto yielding = health_.yield_reason()) {
            // No more ground truth from this world; stay visible in health a moment, then go.
            shutdown.wait_for(std::chrono::seconds(2));
            throw std::runtime_error(*yielding);
        }
        const TimePoint now = clock_.now();
        if (duration_s > 0 && to_seconds(now - start) >= duration_s) {
            break;
        }
        std::unique_lock sim_lock(sim_mutex_);
        sim_.set_efforts(current_efforts(now));
        for (long i = 0; i < steps_per_tick; ++i) {
            sim_.step();
        }
        const auto s = sim_.state();
        out.time_s(sim_.time_s());
        out.north_m(s.north_m);
        out.east_m(s.east_m);
        out.depth_m(s.depth_m);
        out.heading_rad(s.heading_rad);
        out.surge_mps(s.u);
        out.sway_mps(s.v);
        out.heave_mps(s.w);
        out.yaw_rate_radps(s.r);
        out.scenario(sim_.config().scenario_name);
        const bool sensors_due = now - last_sensors >= sensors_period;
        if (sensors_due) {
            const auto& m = sim_.sensors();
            sensed.battery_v(static_cast<float>(m.battery_v()));
            sensed.battery_current_a(static_cast<float>(m.current_a()));
            sensed.hull_temperature_c(static_cast<float>(m.hull_temperature_c()));
            sensed.hull_humidity_pct(static_cast<float>(m.hull_humidity_pct()));
            sensed.leak_probe_wet(m.leak_probe_wet());
            sensed.gripper_position(static_cast<float>(m.gripper_position()));
            sensed.gripper_contact(m.gripper_contact());
            last_sensors = now;
        }
        const auto nav = sim_.navigation().reading();
        if (nav) {
            navigation.pressure_pa(nav->pressure_pa);
            navigation.water_temperature_c(static_cast<float>(sim_.config().sensors.water_temperature_c));
            navigation.heading_deg(nav->heading_deg);
            navigation.roll_deg(nav->roll_deg);
            navigation.pitch_deg(nav->pitch_deg);
            navigation.yaw_rate_dps(nav->yaw_rate_dps);
        }
        sim_lock.unlock();
        state_writer_.publish(out);
        if (sensors_due) {
            sensors_writer_.publish(sensed);
        }
        if (nav) {
            navigation_writer_.publish(navigation);
        }

        ticker.wait_next();
    }
}

}  // namespace tritonz::sim
