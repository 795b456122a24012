// tritonz-recorder: the vehicle's black box. Every topic into MCAP dive files, split by size and
// time, never past the free-space floor.
#include <spdlog/spdlog.h>

#include "recorder_node.hpp"
#include "tritonz/runtime/service_main.hpp"

namespace tritonz::recorder {

class RecorderService {
public:
    static constexpr ServiceInfo kInfo{"recorder", "every topic of the vehicle into MCAP dive files", "recorder.yaml"};
    struct Options {
        std::string directory;
    };
    static void add_options(CLI::App& app, Options& o) {
        app.add_option("--directory", o.directory, "override the config's dive directory");
    }

    RecorderService(ServiceEnv& env, const Options& o) {
        auto& c = env.config();
        const auto configured = c.text("directory", "/var/lib/tritonz/dives");
        const auto dir = o.directory.empty() ? configured : o.directory;
        RecorderParams params;
        params.split_bytes = static_cast<std::uint64_t>(c.number("split_size_mb", 256, 1, 1e6) * 1e6);
        params.split_span_ns = static_cast<std::uint64_t>(c.number("split_minutes", 30, 0.1, 1e5) * 60e9);
        const auto floor = static_cast<std::uint64_t>(c.number("free_space_floor_mb", 500, 0, 1e7) * 1e6);
        const auto policy = c.choice("when_full", "delete-oldest", {"delete-oldest", "stop"}) == "stop"
                                ? recording::FloorPolicy::Stop
                                : recording::FloorPolicy::DeleteOldest;
        spdlog::info("dives in {}, a new file every {:.0f} MB or {:.1f} min, free-space floor {:.0f} MB ({})", dir,
                     static_cast<double>(params.split_bytes) / 1e6, static_cast<double>(params.split_span_ns) / 60e9,
                     static_cast<double>(floor) / 1e6,
                     policy == recording::FloorPolicy::Stop ? "then stop" : "then remove the oldest dive");
        auto& participant = env.participant();
        node_.emplace(participant, participant.options(), recording::DiveDirectory(dir, floor, policy), params);
    }

    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) { node_->run(shutdown, heartbeat); }

private:
    std::optional<RecorderNode> node_;
};

}  // namespace tritonz::recorder

int main(int argc, char** argv) { return tritonz::run_service<tritonz::recorder::RecorderService>(argc, argv); }
