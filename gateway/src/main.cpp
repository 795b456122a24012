// tritonz-gateway: the handheld radio controller's buttons to pilot and gripper commands, and
// the vehicle's state back to its LCD.
#include "gateway_node.hpp"
#include "tritonz/runtime/service_main.hpp"

namespace tritonz::gateway {

class GatewayService {
public:
    static constexpr ServiceInfo kInfo{"gateway", "the handheld radio controller: buttons to commands, state to its LCD",
                                       "gateway.yaml"};
    struct Options {
        std::string device;
    };
    static void add_options(CLI::App& app, Options& o) {
        app.add_option("--device", o.device, "override the config's radio serial device (e.g. a tritonz handheld pty)");
    }

    GatewayService(ServiceEnv& env, const Options& o) : config_(load_gateway_config(env.config())) {
        if (!o.device.empty()) {
            config_.device = o.device;
        }
        node_.emplace(env.participant(), config_, env.clock());
    }

    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) { node_->run(shutdown, heartbeat); }

private:
    GatewayConfig config_;
    std::optional<GatewayNode> node_;
};

}  // namespace tritonz::gateway

int main(int argc, char** argv) { return tritonz::run_service<tritonz::gateway::GatewayService>(argc, argv); }
