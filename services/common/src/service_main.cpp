#include "tritonz/runtime/service_main.hpp"

#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "tritonz/common/fatal.hpp"
#include "tritonz/common/logging.hpp"
#include "tritonz/runtime/cli_options.hpp"
#include "tritonz/runtime/shipped_files.hpp"
#include "tritonz/runtime/systemd_notifier.hpp"

namespace tritonz {

ServiceEnv::ServiceEnv(std::string name, std::string config_path, DdsOptions dds)
    : name_(std::move(name)), config_path_(std::move(config_path)), dds_(std::move(dds)) {}

ServiceEnv::~ServiceEnv() = default;

void ServiceEnv::ready() {
    notifier_ = std::make_unique<SystemdNotifier>(heartbeat_);
    notifier_->ready("tritonz-" + name_ + " in domain " + std::to_string(dds_.domain) + " as vehicle " + dds_.vehicle);
}

const ConfigSection& ServiceEnv::config() {
    if (!config_) {
        config_ = ConfigSection::load_file(config_path_);
    }
    return *config_;
}

namespace {

// The config's `nice`: the control path above video on the Pi's few cores. Linux keeps the nice
// value per thread and new threads inherit it, so it is set before the participant starts its own.
void apply_nice(int nice) {
    if (nice == 0) {
        return;
    }
    if (setpriority(PRIO_PROCESS, 0, nice) != 0) {
        const int err = errno;
        spdlog::warn("cannot run at nice {}: {}{}; running at nice 0", nice, std::strerror(err),
                     nice < 0 && err == EACCES ? " (a raised priority needs root or CAP_SYS_NICE; the systemd unit has it)"
                                               : "");
    }
}

}  // namespace

Participant& ServiceEnv::participant() {
    if (!participant_) {
        if (config_) {
            apply_nice(static_cast<int>(config_->integer("nice", 0, -20, 19)));
            config_->reject_unknown_keys();
        }
        dds_.participant_name = "tritonz-" + name_;
        if (dds_.node.empty()) {
            // The radio gateway writes pilot commands; every other service is the vehicle.
            dds_.node = name_ == "gateway" ? "gateway" : "vehicle";
        }
        participant_ = std::make_unique<Participant>(dds_);
    }
    return *participant_;
}

namespace detail {

int run_service(int argc, char** argv, const ServiceInfo& info, const std::function<void(CLI::App&)>& add_options,
                const std::function<void(ServiceEnv&, const ShutdownSignal&)>& body) {
    const std::string program = "tritonz-" + std::string(info.name);
    install_fatal_handlers(program);
    ShutdownSignal shutdown;  // before any thread starts, so every thread inherits the signal mask

    DdsOptions dds;
    try {
        dds = DdsOptions::from_environment();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", program.c_str(), e.what());
        return kExitUsage;
    }
    std::string config = shipped_config(std::string(info.config_file));
    std::string log_level = "info";
    CLI::App app{program + ": " + std::string(info.summary)};
    add_dds_options(app, dds);
    app.add_option("--config", config, "config file (YAML)")->capture_default_str();
    app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off (env TRITONZ_LOG_LEVEL)")
        ->capture_default_str();
    add_options(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return usage_exit(app, e);
    }
    try {
        init_logging(program, log_level);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", program.c_str(), e.what());
        return kExitUsage;
    }

    try {
        ServiceEnv env(std::string(info.name), config, dds);
        body(env, shutdown);
    } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        spdlog::default_logger()->flush();
        return kExitFailure;
    }
    if (const int sig = shutdown.signal_number(); sig != 0) {
        spdlog::info("stopped by signal {}", sig);
    }
    return kExitOk;
}

}  // namespace detail

}  // namespace tritonz
