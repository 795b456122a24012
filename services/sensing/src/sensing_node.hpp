#pragma once
// Wires the monitors to a backend and the data space: sensing/environment at 1 Hz,
// sensing/battery at 2 Hz, sensing/leak on change and at 1 Hz (state class: a late joiner sees a
// leak at once). Sensors are polled on one 10 Hz loop; the DHT11 on its own schedule. With a
// navigation backend, sensing/depth at 25 Hz and sensing/attitude at 50 Hz, each on a thread of
// its own (an MS5837 read takes 18 ms, a DHT11 read 20).

#include <atomic>
#include <mutex>
#include <stop_token>

#include "tritonz/common/heartbeat.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/runtime/health.hpp"
#include "tritonz/runtime/participant.hpp"
#include "tritonz/sensing/monitors.hpp"
#include "tritonz/sensing/navigation.hpp"
#include "tritonz/sensing/navigation_backend.hpp"
#include "tritonz/sensing/sensor_backend.hpp"

namespace tritonz::sensing {

struct SensingMonitors {
    EnvironmentMonitor environment;
    BatteryMonitor battery;
    LeakMonitor leak;
    std::string leak_location;
    DepthEstimate depth;
    AttitudeEstimate attitude;
};

class SensingNode {
public:
    // `navigation`: null when there is none (backend none).
    SensingNode(Participant& participant, SensingMonitors& monitors, SensorBackend& backend, SimSensorBackend* sim,
                NavigationBackend* navigation, Clock& clock);
    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat);

private:
    void publish_leak(bool force);
    void depth_loop(const ShutdownSignal& shutdown, const std::stop_token& stop);
    void attitude_loop(const ShutdownSignal& shutdown, const std::stop_token& stop);

    // State first.
    SensingMonitors& m_;
    SensorBackend& backend_;
    SimSensorBackend* sim_;  // the same backend when it is the simulator's: fed from sim/sensors
    NavigationBackend* navigation_;
    // For health, from their threads: the last reading's validity and when it was published (a
    // thread stuck in an I2C call publishes nothing, and its reading is no longer valid).
    std::atomic<bool> depth_valid_{true}, attitude_valid_{true};
    std::atomic<std::int64_t> depth_published_ns_{0}, attitude_published_ns_{0};
    Clock& clock_;
    msg::Environment environment_msg_;
    msg::Battery battery_msg_;
    msg::Leak leak_msg_;
    std::optional<std::pair<bool, bool>> last_leak_;  // (detected, humidity_warning) published last
    // Writers next.
    HealthReporter health_;
    Writer<msg::Environment> environment_writer_;
    Writer<msg::Battery> battery_writer_;
    Writer<msg::Leak> leak_writer_;
    Writer<msg::Depth> depth_writer_;
    Writer<msg::Attitude> attitude_writer_;
    // Readers last.
    Reader<msg::SimSensors> sim_reader_;
    Reader<msg::SimNavigation> sim_navigation_reader_;
};

}  // namespace tritonz::sensing
