// tritonz-propulsion: allocation, arming, failsafe and thruster outputs.
#include <CLI/CLI.hpp>

#include "propulsion_node.hpp"
#include "tritonz/common/logging.hpp"
#include "tritonz/runtime/cli_options.hpp"

int main(int argc, char** argv) {
    tritonz::ShutdownSignal shutdown;
    std::string config = std::string(TRITONZ_DEPLOY_DIR) + "/config/propulsion.yaml";
    std::string backend;
    std::string log_level = "info";
    tritonz::DdsOptions dds;
    try {
        dds = tritonz::DdsOptions::from_environment();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tritonz-propulsion: %s\n", e.what());
        return 2;
    }
    CLI::App app{"tritonz-propulsion: pilot commands to thruster outputs, with arming and failsafes"};
    tritonz::add_dds_options(app, dds);
    app.add_option("--config", config, "propulsion config (YAML)")->capture_default_str();
    app.add_option("--backend", backend, "override the config's output backend")
        ->check(CLI::IsMember({"sim", "pca9685", "sysfs-pwm"}));
    app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    tritonz::init_logging("tritonz-propulsion", log_level);
    try {
        using namespace tritonz;
        using namespace tritonz::propulsion;
        const auto root = ConfigSection::load_file(config);
        const Frame frame = load_frame_file(root.file_path("frame_file", "frame.yaml"));
        const auto params = load_controller_params(root, frame);
        auto outputs = load_output_config(root);
        const double rate_hz = root.number("rate_hz", 50.0, 5.0, 1000.0);
        root.reject_unknown_keys();
        if (!backend.empty()) {
            outputs.backend = backend;
        }
        PropulsionController controller(frame, params);
        auto stack = make_output(outputs, params.channels, params.pwm);
        dds.participant_name = "tritonz-propulsion";
        Participant participant(dds);
        SteadyClock clock;
        PropulsionNode node(participant, frame, controller, *stack.output, clock, rate_hz);
        spdlog::info("frame '{}', backend {}, {} Hz; pilot timeout {:.2f} s, disarm after {:.2f} s", frame.name,
                     stack.output->name(), rate_hz, to_seconds(params.pilot_timeout), to_seconds(params.disarm_timeout));
        for (const auto dof : controller.allocator().unachievable()) {
            static const char* names[] = {"surge", "sway", "heave", "yaw"};
            spdlog::info("this frame cannot produce {}; commands for it are reported, not faked",
                         names[static_cast<int>(dof)]);
        }
        node.run(shutdown);
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        return 1;
    }
    return 0;
}
