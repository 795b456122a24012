#include "tritonz/runtime/service_main.hpp"

#include <spdlog/spdlog.h>
#include <sched.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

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

// The config's `cpu_policy` and `nice`: the control path above video on the Pi's few cores. Linux
// keeps both per thread and new threads inherit them, so they are set on every thread there is
// (the signal thread is older than the config) before the participant starts its own.
std::vector<pid_t> own_threads() {
    std::vector<pid_t> tids;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task", ec)) {
        tids.push_back(static_cast<pid_t>(std::stol(entry.path().filename().string())));
    }
    return tids;
}

void apply_scheduling(const std::string& policy, int nice) {
    const std::vector<pid_t> threads = own_threads();
    if (policy == "idle") {
        // SCHED_IDLE: any other runnable thread preempts this process at once, where a nice
        // value only shares the CPU out (at nice 10, command p99 with video was 1.8-2.3x its
        // value without; idle, 1.0-1.7x in four runs of five). Lowering a priority needs no privilege.
        const sched_param none{};
        bool all = true;
        for (const pid_t tid : threads) {
            all = sched_setscheduler(tid, SCHED_IDLE, &none) == 0 && all;
        }
        if (all) {
            return;
        }
        spdlog::warn("cannot run with cpu_policy idle: {}; running at nice {}", std::strerror(errno), nice);
    }
    if (nice == 0) {
        return;
    }
    for (const pid_t tid : threads) {
        if (setpriority(PRIO_PROCESS, static_cast<id_t>(tid), nice) != 0) {
            const int err = errno;
            spdlog::warn("cannot run at nice {}: {}{}; running at nice 0", nice, std::strerror(err),
                         nice < 0 && err == EACCES
                             ? " (a raised priority needs root or CAP_SYS_NICE; the systemd unit has it)"
                             : "");
            return;
        }
    }
}

}  // namespace

Participant& ServiceEnv::participant() {
    if (!participant_) {
        if (config_) {
            apply_scheduling(config_->choice("cpu_policy", "normal", {"normal", "idle"}),
                             static_cast<int>(config_->integer("nice", 0, -20, 19)));
            config_->reject_unknown_keys();
        }
        dds_.participant_name = "tritonz-" + name_;
        if (dds_.node.empty()) {
            // The radio gateway writes pilot commands; every other service is the vehicle.
            dds_.node = name_ == "gateway" ? "gateway" : "vehicle";
        }
        // With keys, said before the participant starts: Fast DDS prints its own [SECURITY
        // Error] lines while it starts, and they read better after the line that says what was
        // asked for. Without, said once it runs (a broken profile stays a one-line error).
        if (!dds_.keys_dir.empty()) {
            spdlog::info("DDS Security on: node '{}', keys {} (peers without this vehicle's certificates are not heard)", dds_.node,
                         dds_.keys_dir);
        }
        participant_ = std::make_unique<Participant>(dds_);
        if (dds_.keys_dir.empty()) {
            spdlog::info("DDS Security off (no keys: TRITONZ_KEYS): any host on the network can read and command");
        }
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
        return usage_exit(app, e, program);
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
