// tritonz bag info FILE: what a recording holds, from its summary (instant on a large file), or
// from a scan of what a cut file still holds.
#include <ctime>
#include <iostream>

#include "context.hpp"
#include "tritonz/recording/mcap.hpp"

namespace tritonz::cli {

namespace {

std::string utc(std::uint64_t ns) {
    const std::time_t t = static_cast<std::time_t>(ns / 1'000'000'000);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
    return fmt::format("{}.{:03d}", buf, static_cast<int>(ns / 1'000'000 % 1000));
}

int run_bag_info(Context& ctx, const std::string& file) {
    recording::Summary s;
    try {
        auto reader = recording::Reader::open_file(file);
        s = reader.summary();
    } catch (const recording::McapError& e) {
        return fail(ctx, file + ": " + e.what());
    }
    const auto& st = s.statistics;
    const double duration = st.message_count > 0 ? static_cast<double>(st.message_end_time - st.message_start_time) / 1e9 : 0.0;
    std::cout << fmt::format("file:      {} ({:.2f} MB)\n", file, static_cast<double>(s.file_bytes) / 1e6);
    if (s.has_summary) {
        std::cout << "summary:   yes\n";
    } else {
        std::cout << fmt::format("summary:   none: the file was cut ({}); {:.2f} MB of it read back. `tritonz bag repair` writes one\n",
                                 s.cut_reason, static_cast<double>(s.readable_bytes) / 1e6);
    }
    std::cout << fmt::format("library:   {}\n", s.library.empty() ? "(not given)" : s.library);
    if (st.message_count > 0) {
        std::cout << fmt::format("duration:  {:.3f} s, {} to {} UTC\n", duration, utc(st.message_start_time), utc(st.message_end_time));
    } else {
        std::cout << "duration:  0 s (no messages)\n";
    }
    std::string compression;
    for (const auto& c : s.chunks) {
        if (compression.find(c.compression.empty() ? "none" : c.compression) == std::string::npos) {
            compression += (compression.empty() ? "" : ", ") + (c.compression.empty() ? std::string("none") : c.compression);
        }
    }
    std::cout << fmt::format("messages:  {} in {} chunks{}\n", st.message_count, st.chunk_count,
                             compression.empty() ? "" : " (" + compression + ")");
    std::cout << "topics:\n";
    std::size_t width = 5;
    for (const auto& [id, c] : s.channels) {
        width = std::max(width, c.topic.size());
    }
    for (const auto& [id, c] : s.channels) {
        const auto n = st.channel_message_counts.count(id) ? st.channel_message_counts.at(id) : 0;
        const auto schema = s.schemas.find(c.schema_id);
        const auto meta = [&](const char* k) {
            const auto it = c.metadata.find(k);
            return it == c.metadata.end() ? std::string() : it->second;
        };
        std::cout << fmt::format("  {:<{}}  {:>7} msgs  {:>7.2f} Hz  {}  [{}{}{}]\n", c.topic, width, n,
                                 duration > 0 ? static_cast<double>(n) / duration : 0.0,
                                 schema == s.schemas.end() ? std::string("(no schema)") : schema->second.name, meta("partition"),
                                 meta("qos_class").empty() ? "" : ", " + meta("qos_class"),
                                 meta("writer").empty() ? "" : ", " + meta("writer"));
    }
    return 0;
}

}  // namespace

void add_bag_info(CLI::App& bag, Context& ctx) {
    auto file = std::make_shared<std::string>();
    auto* cmd = bag.add_subcommand("info", "duration, size, topics with types, counts and rates of a recording");
    cmd->add_option("file", *file, "an MCAP file")->required();
    cmd->callback([&ctx, file] { run_bag_info(ctx, *file); });
}

}  // namespace tritonz::cli
