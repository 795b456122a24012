// tritonz-video: the camera as JPEG frames on video/frame, objects found on video/detections.
#include <spdlog/spdlog.h>

#include "tritonz/runtime/latest.hpp"
#include "tritonz/runtime/service_main.hpp"
#include "video_node.hpp"

namespace tritonz::video {

class VideoService {
public:
    static constexpr ServiceInfo kInfo{"video", "camera frames as JPEG on the data space, with object detection",
                                       "video.yaml"};
    struct Options {
        std::string backend;
    };
    static void add_options(CLI::App& app, Options& o) {
        app.add_option("--backend", o.backend, "override the config's capture backend")
            ->check(checks::one_of({"sim", "v4l2", "gstreamer", "file"}));
    }

    VideoService(ServiceEnv& env, const Options& o) {
        const auto& config = env.config();
        auto source = load_source_config(config);
        if (!o.backend.empty()) {
            source.backend = o.backend;
        }
        const VideoLevel configured{source.width, source.height, source.fps,
                                    static_cast<int>(config.integer("jpeg_quality", 80, 10, 100))};
        const auto adaptation = config.section("adaptation");
        const int low_quality = static_cast<int>(adaptation.integer("low_quality", 50, 10, 100));
        AdaptationParams ap;
        ap.step_down_pct = adaptation.number("step_down_pct", 10.0, 0.1, 100.0);
        ap.step_up_pct = adaptation.number("step_up_pct", 2.0, 0.0, 100.0);
        ap.recover = from_seconds(adaptation.number("recover_s", 5.0, 0.5, 600.0));
        ap.hold = from_seconds(adaptation.number("hold_s", 2.0, 0.1, 600.0));
        VideoNodeParams params;
        params.budget_bytes_per_s =
            static_cast<std::uint32_t>(config.integer("budget_bytes_per_s", 3000000, 10000, 100000000));
        detector_.emplace(load_detector_config(config.section("detection")));
        adapter_.emplace(make_ladder(configured, low_quality), ap);
        env.dds().video_budget_bytes_per_s = params.budget_bytes_per_s;
        auto& participant = env.participant();
        if (source.backend == "sim") {
            // The scene pans with the simulated vehicle where its ground truth is heard.
            heading_.emplace(participant, topics::sim_ground_truth);
            heading_source_ = [this]() -> std::optional<double> {
                const auto s = heading_->value();
                return s ? std::optional<double>(s->heading_rad()) : std::nullopt;
            };
        }
        source_ = make_frame_source(source, heading_source_);
        node_.emplace(participant, *source_, *detector_, *adapter_, params, env.clock());
        spdlog::info("backend {}, {}x{} at {:.0f} fps, quality {}, {} levels, budget {:.0f} kB/s", source_->name(),
                     configured.width, configured.height, configured.fps, configured.jpeg_quality, adapter_->levels(),
                     params.budget_bytes_per_s / 1e3);
    }

    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) { node_->run(shutdown, heartbeat); }

private:
    std::optional<ObjectDetector> detector_;
    std::optional<QualityAdapter> adapter_;
    std::optional<Latest<msg::VehicleState>> heading_;
    HeadingSource heading_source_;
    std::unique_ptr<FrameSource> source_;
    std::optional<VideoNode> node_;  // last: it uses everything above
};

}  // namespace tritonz::video

int main(int argc, char** argv) { return tritonz::run_service<tritonz::video::VideoService>(argc, argv); }
