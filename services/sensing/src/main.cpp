// tritonz-sensing: hull temperature and humidity (DHT11), battery (ADS1115), the leak probe,
// depth (MS5837-30BA) and attitude (BNO055).
#include <spdlog/spdlog.h>

#include "sensing_node.hpp"
#include "tritonz/runtime/service_main.hpp"

namespace tritonz::sensing {

class SensingService {
public:
    static constexpr ServiceInfo kInfo{"sensing", "hull environment, battery and leak, read and judged", "sensing.yaml"};
    struct Options {
        std::string backend;
    };
    static void add_options(CLI::App& app, Options& o) {
        app.add_option("--backend", o.backend, "override the config's sensor backend")->check(checks::one_of({"sim", "linux", "mcu"}));
    }

    SensingService(ServiceEnv& env, const Options& o)
        : backend_config_(backend_config(env.config(), o)),
          navigation_config_(load_navigation_config(env.config(), backend_config_.backend)),
          monitors_{EnvironmentMonitor(load_environment_params(env.config().section("environment"))),
                    BatteryMonitor(load_battery_params(env.config().section("battery"))),
                    LeakMonitor(load_leak_params(env.config().section("leak"))),
                    env.config().section("leak").text("location", "hull"),
                    DepthEstimate(depth_params(env.config())),
                    AttitudeEstimate(load_attitude_params(env.config().section("attitude")))} {
        backend_ = make_backend(backend_config_, env.clock());
        navigation_ = make_navigation_backend(navigation_config_, env.clock());
        node_.emplace(env.participant(), monitors_, *backend_, dynamic_cast<SimSensorBackend*>(backend_.get()),
                      navigation_.get(), env.clock());
        spdlog::info("backend {}, navigation {}", backend_->name(), navigation_ ? navigation_->name() : "none");
    }

    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) { node_->run(shutdown, heartbeat); }

private:
    static BackendConfig backend_config(const ConfigSection& root, const Options& o) {
        auto c = load_backend_config(root);
        if (!o.backend.empty()) {
            c.backend = o.backend;
        }
        return c;
    }
    // The simulated vehicle starts underwater: its surface is the simulator's air pressure, the
    // standard atmosphere, unless the config fixes another.
    DepthParams depth_params(const ConfigSection& root) const {
        auto p = load_depth_params(root.section("depth"));
        if (!p.surface_pressure_pa && navigation_config_.backend == "sim") {
            p.surface_pressure_pa = DepthEstimate::kStandardAtmospherePa;
        }
        return p;
    }

    BackendConfig backend_config_;          // before monitors_: depth_params reads navigation_config_
    NavigationConfig navigation_config_;
    SensingMonitors monitors_;
    std::unique_ptr<SensorBackend> backend_;
    std::unique_ptr<NavigationBackend> navigation_;
    std::optional<SensingNode> node_;
};

}  // namespace tritonz::sensing

int main(int argc, char** argv) { return tritonz::run_service<tritonz::sensing::SensingService>(argc, argv); }
