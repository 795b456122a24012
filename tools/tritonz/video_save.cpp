// tritonz video save: frames of video/frame to a video file (MJPEG AVI), or with --snapshots DIR
// a JPEG of the newest frame each time `s` or space is pressed (`q` ends; keys come from the
// terminal or a pipe), or with --every-frame each frame as its own JPEG. Snapshots are the bytes
// as received, named by sequence and capture time. Reports what came: frames, gaps, order,
// frames that did not decode, latency.
#include <poll.h>
#include <unistd.h>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "context.hpp"
#include "raw_terminal.hpp"
#include "video_receiver.hpp"

namespace tritonz::cli {

void add_video_save(CLI::App& video_cmd, Context& ctx) {
    struct Options {
        std::string output;
        std::string snapshots;
        int frames = 0;
        double seconds = 0;
        double timeout = 5;
        bool every_frame = false;
    };
    auto o = std::make_shared<Options>();
    auto* cmd = video_cmd.add_subcommand("save", "frames to a video file, or each as a JPEG (--snapshots DIR)");
    cmd->add_option("output", o->output, "video file to write (.avi, MJPEG)");
    cmd->add_option("--snapshots", o->snapshots, "a JPEG DIR/frame-<seq>-<capture ns>.jpg per press of s or space (q quits)");
    cmd->add_flag("--every-frame", o->every_frame, "with --snapshots: every frame, no keys");
    cmd->add_option("--frames", o->frames, "stop after this many frames (0: until Ctrl-C or --seconds)")->check(checks::at_least(0));
    cmd->add_option("--seconds", o->seconds, "stop after this long (0: no limit)")->check(checks::non_negative());
    cmd->add_option("--timeout", o->timeout, "give up when no frame comes for this long")->capture_default_str();
    cmd->callback([&ctx, o] {
        if (o->output.empty() == o->snapshots.empty()) {
            usage_fail(ctx, "video save needs a video file or --snapshots DIR (one of the two)");
            return;
        }
        if (o->every_frame && o->snapshots.empty()) {
            usage_fail(ctx, "--every-frame goes with --snapshots DIR");
            return;
        }
        if (!o->snapshots.empty()) {
            std::filesystem::create_directories(o->snapshots);
        }
        // Keys for snapshots: a terminal in raw mode, or whatever a pipe sends.
        const bool keys = !o->snapshots.empty() && !o->every_frame;
        std::optional<RawTerminal> raw;
        if (keys && isatty(STDIN_FILENO)) {
            raw.emplace("video save --snapshots");
            std::cerr << "s or space: snapshot, q: quit\n";
        }
        bool stdin_open = keys;
        int snapshots = 0;
        const auto write_jpeg = [&](const ReceivedFrame& f) {
            save_jpeg(f, fmt::format("{}/frame-{:08}-{}.jpg", o->snapshots, f.seq, f.capture_ns));
        };
        Participant p(ctx.dds);
        VideoReceiver video(p, "tritonz-video-save");
        cv::VideoWriter writer;
        const auto start = std::chrono::steady_clock::now();
        auto last_frame_at = start;
        std::uint64_t last = 0;
        int saved = 0, undecodable = 0, out_of_order = 0, gaps = 0;
        std::uint32_t first_seq = 0, last_seq = 0;
        std::vector<double> latency_ms;
        while (!ctx.shutdown->requested()) {
            if (o->frames > 0 && saved >= o->frames) {
                break;
            }
            if (o->seconds > 0 && std::chrono::steady_clock::now() - start > from_seconds(o->seconds)) {
                break;
            }
            bool quit = false;
            while (stdin_open) {
                pollfd pf{STDIN_FILENO, POLLIN, 0};
                if (poll(&pf, 1, 0) <= 0) {
                    break;
                }
                char c = 0;
                if (read(STDIN_FILENO, &c, 1) != 1) {
                    stdin_open = false;  // the pipe ended: no more keys, saving goes on
                    break;
                }
                if (c == 'q') {
                    quit = true;
                } else if ((c == 's' || c == ' ') && video.latest()) {
                    write_jpeg(*video.latest());
                    std::cerr << fmt::format("snapshot {}: frame {}\n", ++snapshots, video.latest()->seq);
                }
            }
            if (quit) {
                break;
            }
            const auto f = video.wait_newer(last, std::chrono::milliseconds(100));
            if (!f && std::chrono::steady_clock::now() - last_frame_at < from_seconds(o->timeout)) {
                continue;
            }
            if (!f) {
                if (saved == 0) {
                    fail(ctx, fmt::format("no video frame within {:.1f} s (is tritonz-video running?)", o->timeout));
                    return;
                }
                break;
            }
            last = f->receipt_ns;
            last_frame_at = std::chrono::steady_clock::now();
            if (saved > 0 && f->seq <= last_seq) {
                ++out_of_order;
            } else if (saved > 0 && f->seq > last_seq + 1) {
                gaps += static_cast<int>(f->seq - last_seq - 1);
            }
            first_seq = saved == 0 ? f->seq : first_seq;
            last_seq = f->seq;
            latency_ms.push_back((static_cast<double>(f->receipt_ns) - static_cast<double>(f->capture_ns)) / 1e6);
            const cv::Mat img = cv::imdecode(f->jpeg, cv::IMREAD_COLOR);
            if (img.empty()) {
                ++undecodable;
                continue;
            }
            if (o->every_frame) {
                write_jpeg(*f);
            } else if (keys) {
                // Frames are counted; only key presses write.
            } else {
                if (!writer.isOpened() &&
                    !writer.open(o->output, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30,
                                 {img.cols, img.rows})) {
                    fail(ctx, "cannot write " + o->output);
                    return;
                }
                writer.write(img);
            }
            ++saved;
        }
        std::sort(latency_ms.begin(), latency_ms.end());
        if (keys) {
            std::cout << fmt::format("{} snapshots in {}\n", snapshots, o->snapshots);
        }
        std::cout << fmt::format("{} {} frames (seq {}..{}), {} lost, {} out of order, {} undecodable, capture to "
                                 "receipt median {:.1f} ms\n",
                                 keys ? "received" : "saved", saved, first_seq, last_seq, gaps, out_of_order, undecodable,
                                 latency_ms.empty() ? 0.0 : latency_ms[latency_ms.size() / 2]);
        if (undecodable > 0 || out_of_order > 0) {
            ctx.exit_code = 1;
        }
    });
}

}  // namespace tritonz::cli
