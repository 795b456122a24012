// tritonz video view: the camera in an OpenCV window with the detections drawn over their frame;
// `s` writes a snapshot (the JPEG as received) into the current folder, `q` or Esc closes.
#include <fmt/format.h>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <iostream>

#include "context.hpp"
#include "video_receiver.hpp"

namespace tritonz::cli {

void add_video_view(CLI::App& video_cmd, Context& ctx) {
    auto* cmd = video_cmd.add_subcommand("view", "the camera in a window, with detections (needs a display)");
    cmd->callback([&ctx] {
        const auto set = [](const char* name) { const char* v = std::getenv(name); return v != nullptr && *v != '\0'; };
        if (!set("DISPLAY") && !set("WAYLAND_DISPLAY")) {
            fail(ctx, "video view needs a display (DISPLAY is not set); use `tritonz web` or `tritonz video save`");
            return;
        }
        Participant p(ctx.dds);
        VideoReceiver video(p, "tritonz-video-view");
        const std::string title = fmt::format("TritonZ {} video", ctx.dds.vehicle);
        cv::namedWindow(title, cv::WINDOW_AUTOSIZE);
        std::uint64_t last = 0;
        while (!ctx.shutdown->requested()) {
            if (const auto f = video.wait_newer(last, std::chrono::milliseconds(30))) {
                last = f->receipt_ns;
                cv::Mat img = cv::imdecode(f->jpeg, cv::IMREAD_COLOR);
                if (img.empty()) {
                    continue;  // a frame that does not decode costs one frame
                }
                // Boxes of a frame more than half a second older than this one are not drawn.
                if (const auto d = video.detections(); d && f->seq - d->frame_seq() <= 15) {
                    for (const auto& o : d->objects()) {
                        const auto w = static_cast<float>(img.cols), h = static_cast<float>(img.rows);
                        const cv::Rect r(static_cast<int>(o.x() * w), static_cast<int>(o.y() * h),
                                         static_cast<int>(o.width() * w), static_cast<int>(o.height() * h));
                        cv::rectangle(img, r, cv::Scalar(60, 255, 60), 2);
                        cv::putText(img, o.label().to_string(), {r.x, std::max(12, r.y - 4)}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                                    cv::Scalar(60, 255, 60), 1, cv::LINE_AA);
                    }
                }
                cv::imshow(title, img);
            }
            const int key = cv::waitKey(1);
            if (key == 'q' || key == 27) {
                break;
            }
            if (key == 's') {
                if (const auto f = video.latest()) {
                    const std::string name = fmt::format("snapshot-{:08}-{}.jpg", f->seq, f->capture_ns);
                    save_jpeg(*f, name);
                    std::cout << "snapshot " << name << std::endl;
                }
            }
        }
        cv::destroyAllWindows();
    });
}

}  // namespace tritonz::cli
