#include "sensing_node.hpp"

#include <spdlog/spdlog.h>

namespace tritonz::sensing {

namespace {
constexpr Duration kTick = std::chrono::milliseconds(100);
}

SensingNode::SensingNode(Participant& participant, SensingMonitors& monitors, SensorBackend& backend,
                         SimSensorBackend* sim, Clock& clock)
    : m_(monitors),
      backend_(backend),
      sim_(sim),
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
        const bool bad = !m_.environment.valid() || !m_.battery.valid() || !m_.leak.valid();
        if (bad != degraded && tick > 20) {  // after 2 s: the first reads have had their chance
            degraded = bad;
            health_.set(bad ? msg::HEALTH_DEGRADED : msg::HEALTH_OK,
                        bad ? fmt::format("invalid:{}{}{}", m_.environment.valid() ? "" : " environment",
                                          m_.battery.valid() ? "" : " battery", m_.leak.valid() ? "" : " leak probe")
                            : "backend " + backend_.name());
        }
        ++tick;
        ticker.wait_next();
    }
}

}  // namespace tritonz::sensing
