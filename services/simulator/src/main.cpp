// tritonz-sim: the simulated TritonZ in the data space.
#include <CLI/CLI.hpp>

#include "simulator_node.hpp"
#include "tritonz/common/logging.hpp"
#include "tritonz/runtime/cli_options.hpp"

int main(int argc, char** argv) {
    tritonz::ShutdownSignal shutdown;
    auto dds = tritonz::DdsOptions::from_environment();
    std::string config = std::string(TRITONZ_DEPLOY_DIR) + "/config/sim.yaml";
    std::string scenario;
    double duration_s = 0;
    std::string log_level = "info";

    CLI::App app{"tritonz-sim: the paper's TritonZ dynamics, in real time, in the data space"};
    tritonz::add_dds_options(app, dds);
    app.add_option("--config", config, "simulator config (YAML)")->capture_default_str();
    app.add_option("--scenario", scenario, "scenario file replacing the config's (e.g. deploy/config/scenarios/waves.yaml)");
    app.add_option("--duration", duration_s, "stop after this many seconds (0: run until Ctrl-C)")->check(CLI::NonNegativeNumber);
    app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    tritonz::init_logging("tritonz-sim", log_level);
    try {
        dds.participant_name = "tritonz-sim";
        auto sim_config = tritonz::sim::load_sim_config(config, scenario);
        tritonz::sim::Simulator simulator(std::move(sim_config));
        tritonz::Participant participant(dds);
        tritonz::SteadyClock clock;
        tritonz::sim::SimulatorNode node(participant, simulator, clock);
        node.run(shutdown, duration_s);
        spdlog::info("stopped after {:.1f} s of simulated time", simulator.time_s());
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
    return 0;
}
