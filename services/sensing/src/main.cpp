// tritonz-sensing: hull temperature and humidity (DHT11), battery (ADS1115), the leak probe.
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
        : monitors_{EnvironmentMonitor(load_environment_params(env.config().section("environment"))),
                    BatteryMonitor(load_battery_params(env.config().section("battery"))),
                    LeakMonitor(load_leak_params(env.config().section("leak"))),
                    env.config().section("leak").text("location", "hull")} {
        auto c = load_backend_config(env.config());
        if (!o.backend.empty()) {
            c.backend = o.backend;
        }
        backend_ = make_backend(c, env.clock());
        node_.emplace(env.participant(), monitors_, *backend_, dynamic_cast<SimSensorBackend*>(backend_.get()), env.clock());
        spdlog::info("backend {}", backend_->name());
    }

    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) { node_->run(shutdown, heartbeat); }

private:
    SensingMonitors monitors_;
    std::unique_ptr<SensorBackend> backend_;
    std::optional<SensingNode> node_;
};

}  // namespace tritonz::sensing

int main(int argc, char** argv) { return tritonz::run_service<tritonz::sensing::SensingService>(argc, argv); }
