#pragma once
// The one way a TritonZ service process starts, runs and ends (as PX4's ModuleBase gives every
// module the same start, stop and status). A service's main.cpp is one line:
//
//     int main(int argc, char** argv) { return tritonz::run_service<tritonz::foo::FooService>(argc, argv); }
//
// where FooService provides
//
//     static constexpr ServiceInfo kInfo{"foo", "what it does", "foo.yaml"};
//     struct Options { ... };                                  // its own command-line options
//     static void add_options(CLI::App& app, Options& o);      // declares them
//     FooService(ServiceEnv& env, const Options& o);           // reads config, opens hardware, builds its node
//     void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat);
//                                      // until shutdown, beating once a cycle; leaves hardware safe
//
// run_service owns what must not drift between services: the data-space options (--domain,
// --vehicle, --profiles and their environment variables), --config and --log-level, signal
// handling, logging, the order of start-up, systemd's notify protocol (READY=1 between the
// constructor and run, the watchdog fed while run's loop beats), and the exit codes:
//     0  stopped on request
//     1  could not run: bad config, missing device, DDS failure (one log line says which)
//     2  usage: unknown option, bad value, bad environment variable
//
// The node shape every service follows (see services/propulsion/src/propulsion_node.hpp):
//   1. state and the mutex that guards it, first;
//   2. then writers (and the HealthReporter);
//   3. readers last. Members are destroyed in reverse order, so readers go first and no reader
//      callback can run against state that is already gone. Readers are made in the
//      constructor body, after everything their callbacks touch exists.

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/common/heartbeat.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/runtime/cli_options.hpp"
#include "tritonz/runtime/participant.hpp"

namespace tritonz {

class SystemdNotifier;

struct ServiceInfo {
    std::string_view name;         // "propulsion": binary tritonz-propulsion, health key "propulsion"
    std::string_view summary;      // one line for --help
    std::string_view config_file;  // default config, in the shipped deploy/config
};

// What run_service hands a service while it starts.
class ServiceEnv {
public:
    ServiceEnv(std::string name, std::string config_path, DdsOptions dds);
    ~ServiceEnv();

    const std::string& name() const { return name_; }
    const std::string& config_path() const { return config_path_; }
    // The --config file, loaded on first use.
    const ConfigSection& config();
    // The process's one participant, created on first use. Ask for it after reading the whole
    // config: keys nobody read are rejected here, before the process joins the data space.
    Participant& participant();
    Clock& clock() { return clock_; }
    // Before participant(): what the participant will be made with (e.g. the video budget).
    DdsOptions& dds() { return dds_; }
    // What run's main loop beats; systemd's watchdog is fed only while it does.
    Heartbeat& heartbeat() { return heartbeat_; }
    // The service is up (tells systemd READY=1 and starts feeding its watchdog).
    void ready();

private:
    std::string name_;
    std::string config_path_;
    DdsOptions dds_;
    std::optional<ConfigSection> config_;
    SteadyClock clock_;
    Heartbeat heartbeat_{clock_};
    std::unique_ptr<Participant> participant_;
    std::unique_ptr<SystemdNotifier> notifier_;  // after the participant: says STOPPING=1 first
};

namespace detail {
int run_service(int argc, char** argv, const ServiceInfo& info, const std::function<void(CLI::App&)>& add_options,
                const std::function<void(ServiceEnv&, const ShutdownSignal&)>& body);
}

template <class Service>
int run_service(int argc, char** argv) {
    typename Service::Options options;
    return detail::run_service(
        argc, argv, Service::kInfo, [&](CLI::App& app) { Service::add_options(app, options); },
        [&](ServiceEnv& env, const ShutdownSignal& shutdown) {
            Service service(env, options);
            env.ready();
            service.run(shutdown, env.heartbeat());
        });
}

}  // namespace tritonz
