// tritonz-manipulation: the gripper servo, press-and-hold, with speed, end-stop and force limits.
#include <spdlog/spdlog.h>

#include "manipulation_node.hpp"
#include "tritonz/runtime/service_main.hpp"

namespace tritonz::manipulation {

class ManipulationService {
public:
    static constexpr ServiceInfo kInfo{"manipulation", "the gripper: press-and-hold commands to a servo pulse",
                                       "manipulation.yaml"};
    struct Options {
        std::string backend;
    };
    static void add_options(CLI::App& app, Options& o) {
        app.add_option("--backend", o.backend, "override the config's servo backend")
            ->check(checks::one_of({"sim", "pca9685", "sysfs-pwm", "mcu"}));
    }

    ManipulationService(ServiceEnv& env, const Options& o)
        : params_(load_gripper_params(env.config())), rate_hz_(env.config().number("rate_hz", 50.0, 5.0, 500.0)) {
        auto servo = load_servo_config(env.config());
        if (!o.backend.empty()) {
            servo.backend = o.backend;
        }
        stack_ = make_servo(servo, params_.pulse_for(params_.start_position));
        const auto resume = stack_.output->resume_pulse();
        controller_.emplace(params_, resume);
        if (resume) {
            spdlog::info("servo already at {} us (position {:.2f}): holding there", *resume, controller_->status().position);
        }
        node_.emplace(env.participant(), *controller_, *stack_.output, env.clock(), rate_hz_);
        spdlog::info("backend {}, pulse {}-{} us (closed-open), at most {:.2f}/s, {} us past contact, command timeout {:.2f} s",
                     stack_.output->name(), params_.closed_us, params_.open_us, params_.max_speed, params_.force_limit_us,
                     to_seconds(params_.command_timeout));
    }

    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) { node_->run(shutdown, heartbeat); }

private:
    GripperParams params_;
    double rate_hz_;
    ServoStack stack_;
    std::optional<GripperController> controller_;
    std::optional<ManipulationNode> node_;  // last: it uses everything above
};

}  // namespace tritonz::manipulation

int main(int argc, char** argv) { return tritonz::run_service<tritonz::manipulation::ManipulationService>(argc, argv); }
