// tritonz-sim: the simulated TritonZ in the data space.
#include "simulator_node.hpp"
#include <spdlog/spdlog.h>

#include "tritonz/runtime/service_main.hpp"

namespace tritonz::sim {

class SimulatorService {
public:
    static constexpr ServiceInfo kInfo{"sim", "the paper's TritonZ dynamics, in real time, in the data space", "sim.yaml"};
    struct Options {
        std::string scenario;
        double duration_s = 0;
    };
    static void add_options(CLI::App& app, Options& o) {
        app.add_option("--scenario", o.scenario, "scenario file replacing the config's (e.g. deploy/config/scenarios/waves.yaml)");
        app.add_option("--duration", o.duration_s, "stop after this many seconds (0: run until Ctrl-C)")
            ->check(checks::non_negative());
    }

    SimulatorService(ServiceEnv& env, const Options& o)
        : simulator_(load_sim_config(env.config_path(), o.scenario)),
          node_(env.participant(), simulator_, env.clock()),
          duration_s_(o.duration_s) {}

    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) {
        node_.run(shutdown, heartbeat, duration_s_);
        spdlog::info("stopped after {:.1f} s of simulated time", simulator_.time_s());
    }

private:
    Simulator simulator_;
    SimulatorNode node_;
    double duration_s_;
};

}  // namespace tritonz::sim

int main(int argc, char** argv) { return tritonz::run_service<tritonz::sim::SimulatorService>(argc, argv); }
