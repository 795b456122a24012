#include "sensing_node.hpp"

#include <spdlog/spdlog.h>

#include <thread>

namespace tritonz::sensing {

namespace {
constexpr Duration kTick = std::chrono::milliseconds(100);
constexpr Duration kDepthTick = std::chrono::milliseconds(40);     // 25 Hz
constexpr Duration kAttitudeTick = std::chrono::milliseconds(20);  // 50 Hz
constexpr Duration kNavigationStale = std::chrono::milliseconds(500);  // then health says invalid
}

SensingNode::SensingNode(Participant& participant, SensingMonitors& monitors, SensorBackend& backend,
                         SimSensorBackend* sim, NavigationBackend* navigation, Clock& clock)
    : m_(monitors),
      backend_(backend),
      sim_(sim),
      navigation_(navigation),
      clock_(clock),
      health_(participant, "sensing"),
      environment_writer_(participant.make_writer(topics::sensing_environment)),
      battery_writer_(participant.make_writer(topics::sensing_battery)),
      leak_writer_(participant.make_writer(topics::sensing_leak)) {
    leak_msg_.location(m_.leak_location);
    health_.yield_to_older(participant, "two sensing services would publish two readings of one sensor");
    if (sim_ != nullptr) {
        sim_reader_ = participant.make_reader(topics::sim_sensors, [this](const msg::SimSensors& s) {
            sim_->feed({s.battery_v(), s.battery_current_a(), s.hull_temperature_c(), s.hull_humidity_pct(), s.leak_probe_wet()});
        });
    }
    if (navigation_ != nullptr) {
        depth_writer_ = participant.make_writer(topics::sensing_depth);
        attitude_writer_ = participant.make_writer(topics::sensing_attitude);
        if (auto* sim_navigation = dynamic_cast<SimNavigationBackend*>(navigation_)) {
            sim_navigation_reader_ =
                participant.make_reader(topics::sim_navigation, [sim_navigation](const msg::SimNavigation& n) {
                    sim_navigation->feed({n.pressure_pa(), n.water_temperature_c(), n.heading_deg(), n.roll_deg(),
                                          n.pitch_deg(), n.yaw_rate_dps()});
                });
        }
    }
}

void SensingNode::depth_loop(const ShutdownSignal& shutdown, const std::stop_token& stop) {
    Ticker ticker(clock_, kDepthTick);
    msg::Depth out;
    while (!shutdown.requested() && !stop.stop_requested()) {
        const TimePoint now = clock_.now();
        const auto line = m_.depth.on_read(navigation_->read_pressure(), now);
        if (!line.empty()) {
            spdlog::warn("{}", line);
        }
        const auto& r = m_.depth.reading();
        out.depth_m(r.depth_m);
        out.pressure_pa(r.pressure_pa);
        out.water_temperature_c(static_cast<float>(r.water_temperature_c));
        out.valid(r.valid);
        out.read_errors(m_.depth.errors());
        depth_valid_ = r.valid;
        depth_writer_.publish(out);
        depth_published_ns_ = clock_.now().count();
        ticker.wait_next();
    }
}

void SensingNode::attitude_loop(const ShutdownSignal& shutdown, const std::stop_token& stop) {
    Ticker ticker(clock_, kAttitudeTick);
    msg::Attitude out;
    while (!shutdown.requested() && !stop.stop_requested()) {
        const TimePoint now = clock_.now();
        const auto line = m_.attitude.on_read(navigation_->read_imu(), now);
        if (!line.empty()) {
            spdlog::warn("{}", line);
        }
        const auto& r = m_.attitude.reading();
        out.roll_rad(r.roll_rad);
        out.pitch_rad(r.pitch_rad);
        out.heading_rad(r.heading_rad);
        out.yaw_rate_radps(r.yaw_rate_radps);
        out.calibration_system(static_cast<std::uint8_t>(r.calibration_system));
        out.calibration_gyro(static_cast<std::uint8_t>(r.calibration_gyro));
        out.calibration_accel(static_cast<std::uint8_t>(r.calibration_accel));
        out.calibration_mag(static_cast<std::uint8_t>(r.calibration_mag));
        out.valid(r.valid);
        out.read_errors(m_.attitude.errors());
        attitude_valid_ = r.valid;
        attitude_writer_.publish(out);
        attitude_published_ns_ = clock_.now().count();
        ticker.wait_next();
    }
}

void SensingNode::publish_leak(bool force) {
    const std::pair now_state{m_.leak.detected(), m_.leak.humidity_warning()};
    if (!force && last_leak_ == now_state && leak_msg_.valid() == m_.leak.valid()) {
        return;
    }
    if (last_leak_ && last_leak_->first != now_state.first) {
        if (now_state.first) {
            spdlog::error("LEAK detected ({})", m_.leak_location);
        } else {
            spdlog::warn("leak probe dry again ({})", m_.leak_location);
        }
    }
    if (now_state.second && (!last_leak_ || !last_leak_->second)) {
        spdlog::warn("hull humidity rising fast: water may be getting in");
    }
    last_leak_ = now_state;
    leak_msg_.detected(now_state.first);
    leak_msg_.humidity_warning(now_state.second);
    leak_msg_.valid(m_.leak.valid());
    leak_writer_.publish(leak_msg_);
}

void SensingNode::run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) {
    health_.set(msg::HEALTH_OK, "backend " + backend_.name());
    // Stopped and joined on every way out of this loop, a yield's exception included.
    std::jthread depth_thread, attitude_thread;
    if (navigation_ != nullptr) {
        depth_thread = std::jthread([&](std::stop_token stop) { depth_loop(shutdown, stop); });
        attitude_thread = std::jthread([&](std::stop_token stop) { attitude_loop(shutdown, stop); });
    }
    Ticker ticker(clock_, kTick);
    long tick = 0;
    bool degraded = false;
    const auto log = [](const std::string& line) {
        if (!line.empty()) {
            spdlog::warn("{}", line);
        }
    };
    while (!shutdown.requested()) {
        heartbeat.beat();
        if (const auto reason = health_.yield_reason()) {
            shutdown.wait_for(std::chrono::seconds(2));  // visible in health a moment, then gone
            throw std::runtime_error(*reason);
        }
        const TimePoint now = clock_.now();
        log(m_.leak.on_probe(backend_.read_leak_probe(), now));
        if (m_.environment.due(now)) {
            log(m_.environment.on_read(backend_.read_environment(), now));
            if (m_.environment.valid()) {
                m_.leak.on_humidity(m_.environment.value().humidity_pct, now);
            }
        }
        if (tick % 5 == 0) {  // 2 Hz
            log(m_.battery.on_read(backend_.read_battery(), now));
            battery_msg_.voltage_v(static_cast<float>(m_.battery.value().voltage_v));
            battery_msg_.current_a(static_cast<float>(m_.battery.value().current_a));
            battery_msg_.remaining_pct(static_cast<float>(m_.battery.remaining_pct()));
            battery_msg_.low(m_.battery.low());
            battery_msg_.critical(m_.battery.critical());
            battery_msg_.valid(m_.battery.valid());
            battery_msg_.read_errors(m_.battery.errors());
            battery_writer_.publish(battery_msg_);
        }
        if (tick % 10 == 0) {  // 1 Hz
            environment_msg_.temperature_c(static_cast<float>(m_.environment.value().temperature_c));
            environment_msg_.humidity_pct(static_cast<float>(m_.environment.value().humidity_pct));
            environment_msg_.valid(m_.environment.valid());
            environment_msg_.read_errors(m_.environment.errors());
            environment_writer_.publish(environment_msg_);
        }
        publish_leak(tick % 10 == 0);
        const auto current = [&](const std::atomic<bool>& valid, const std::atomic<std::int64_t>& published) {
            return navigation_ == nullptr || (valid && now - TimePoint{published.load()} < kNavigationStale);
        };
        const bool depth_ok = current(depth_valid_, depth_published_ns_);
        const bool attitude_ok = current(attitude_valid_, attitude_published_ns_);
        const bool bad = !m_.environment.valid() || !m_.battery.valid() || !m_.leak.valid() || !depth_ok || !attitude_ok;
        if (bad != degraded && tick > 20) {  // after 2 s: the first reads have had their chance
            degraded = bad;
            health_.set(bad ? msg::HEALTH_DEGRADED : msg::HEALTH_OK,
                        bad ? fmt::format("invalid:{}{}{}{}{}", m_.environment.valid() ? "" : " environment",
                                          m_.battery.valid() ? "" : " battery", m_.leak.valid() ? "" : " leak probe",
                                          depth_ok ? "" : " depth", attitude_ok ? "" : " attitude")
                            : "backend " + backend_.name());
        }
        ++tick;
        ticker.wait_next();
    }
}

}  // namespace tritonz::sensing
