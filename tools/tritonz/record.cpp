// tritonz record: the data space into an MCAP file, as it arrives (Foxglove opens it; tritonz
// bag and tritonz play read it back).
#include <filesystem>
#include <iostream>
#include <mutex>

#include "context.hpp"
#include "tritonz/recording/dive_recorder.hpp"
#include "tritonz/recording/topic_capture.hpp"

namespace tritonz::cli {

namespace {

struct RecordOptions {
    std::string out;
    bool all = false;
    std::vector<std::string> topics;
    double duration_s = 0;
    double split_mb = 0;
};

std::string utc_stamp() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
    return buf;
}

int run_record(Context& ctx, const RecordOptions& o) {
    std::vector<const AnyTopic*> topics;
    if (o.all || o.topics.empty()) {
        for (const auto& t : all_topics()) {
            topics.push_back(t.get());
        }
    } else {
        for (const auto& name : o.topics) {
            const AnyTopic* t = topic_or_explain(ctx, name);
            if (t == nullptr) {
                return 1;
            }
            if (std::find(topics.begin(), topics.end(), t) == topics.end()) {
                topics.push_back(t);
            }
        }
    }
    const std::string out = o.out.empty() ? "tritonz-" + ctx.dds.vehicle + "-" + utc_stamp() + ".mcap" : o.out;
    // Split: dive.mcap becomes dive_0.mcap, dive_1.mcap, ... as rosbag2 names its splits.
    const std::filesystem::path base(out);
    recording::DiveOptions options;
    options.split_bytes = static_cast<std::uint64_t>(o.split_mb * 1e6);
    options.file_name = [&](int n) {
        if (options.split_bytes == 0) {
            return out;
        }
        return (base.parent_path() / (base.stem().string() + "_" + std::to_string(n) + base.extension().string())).string();
    };
    std::unique_ptr<recording::DiveRecorder> recorder;
    try {
        recorder = std::make_unique<recording::DiveRecorder>(options);
    } catch (const recording::McapError& e) {
        return fail(ctx, std::string(e.what()) + " (a recording never overwrites a file)");
    }
    std::mutex mutex;
    std::string error;
    std::size_t files_told = 1;
    const std::string first_file = recorder->files().front().path;  // before the capture's threads start
    recording::TopicCapture capture(ctx.dds, topics,
                                    [&](const recording::ChannelInfo& c, std::span<const std::uint8_t> cdr, std::uint64_t log_ns,
                                        std::uint64_t publish_ns) {
                                        std::lock_guard lock(mutex);
                                        if (!error.empty()) {
                                            return;
                                        }
                                        try {
                                            recorder->record(c, cdr, log_ns, publish_ns);
                                        } catch (const recording::McapError& e) {
                                            error = e.what();
                                        }
                                    });
    std::cout << "recording " << topics.size() << " topic" << (topics.size() == 1 ? "" : "s") << " of vehicle '"
              << ctx.dds.vehicle << "' to " << first_file
              << (o.duration_s > 0 ? fmt::format(" for {} s", o.duration_s) : std::string(" until Ctrl-C")) << std::endl;
    SteadyClock clock;
    const auto start = clock.now();
    while (!ctx.shutdown->wait_for(std::chrono::milliseconds(200))) {
        std::lock_guard lock(mutex);
        if (!error.empty()) {
            break;
        }
        for (; files_told < recorder->files().size(); ++files_told) {
            std::cout << "next file " << recorder->files()[files_told].path << std::endl;
        }
        if (o.duration_s > 0 && to_seconds(clock.now() - start) >= o.duration_s) {
            break;
        }
    }
    capture.stop();  // no callback after this
    const auto counts = capture.counts();
    std::lock_guard lock(mutex);
    try {
        recorder->close();
    } catch (const recording::McapError& e) {
        if (error.empty()) {
            error = e.what();
        }
    }
    if (!error.empty()) {
        return fail(ctx, "recording stopped: " + error + "; what was written reads back up to its last complete chunk");
    }
    std::size_t heard = 0;
    for (const auto n : counts) {
        heard += n > 0 ? 1 : 0;
    }
    for (const auto& f : recorder->files()) {
        std::cout << fmt::format("wrote {}: {} messages, {:.2f} MB", f.path, f.messages, static_cast<double>(f.bytes) / 1e6) << "\n";
    }
    std::cout << fmt::format("{} of {} topics had samples", heard, topics.size()) << std::endl;
    return 0;
}

}  // namespace

void add_record(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<RecordOptions>();
    auto* cmd = app.add_subcommand("record", "record topics into an MCAP file (Foxglove opens it; tritonz bag and play read it)");
    cmd->add_option("-o,--output", o->out, "the file (default tritonz-VEHICLE-YYYYmmdd-HHMMSS.mcap); never overwritten");
    cmd->add_flag("--all", o->all, "every topic (the default when none is named)");
    cmd->add_option("topics", o->topics, "topics to record");
    cmd->add_option("--duration", o->duration_s, "stop after this many seconds (default: at Ctrl-C)")->check(CLI::Range(0.1, 1e7));
    cmd->add_option("--split-size", o->split_mb, "a new file each time one reaches this many MB (FILE_0.mcap, FILE_1.mcap, ...)")
        ->check(CLI::Range(1.0, 1e6));
    cmd->callback([&ctx, o] { run_record(ctx, *o); });
}

}  // namespace tritonz::cli
