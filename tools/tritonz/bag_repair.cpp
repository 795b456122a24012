// tritonz bag repair FILE [-o OUT]: a cut recording (a power loss) rewritten with a proper
// summary, from every chunk that reads back.
#include <filesystem>
#include <iostream>

#include "context.hpp"
#include "tritonz/recording/mcap.hpp"

namespace tritonz::cli {

namespace {

int run_bag_repair(Context& ctx, const std::string& file, std::string out) {
    if (out.empty()) {
        const std::filesystem::path p(file);
        out = (p.parent_path() / (p.stem().string() + ".repaired" + p.extension().string())).string();
    }
    try {
        auto reader = recording::Reader::open_file(file);
        const auto& s = reader.summary();
        if (s.has_summary) {
            std::cout << file << " has its summary: nothing to repair\n";
            return 0;
        }
        std::cout << file << " was cut: " << s.cut_reason << "\n";
        const auto kept = recording::repair(file, out);
        std::cout << fmt::format("wrote {}: {} messages, with a summary", out, kept) << std::endl;
    } catch (const recording::McapError& e) {
        return fail(ctx, file + ": " + e.what());
    }
    return 0;
}

}  // namespace

void add_bag_repair(CLI::App& bag, Context& ctx) {
    auto file = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto* cmd = bag.add_subcommand("repair", "rewrite a cut recording with a proper summary");
    cmd->add_option("file", *file, "an MCAP file cut short (no footer)")->required();
    cmd->add_option("-o,--output", *out, "where to write it (default FILE.repaired.mcap); never overwritten");
    cmd->callback([&ctx, file, out] { run_bag_repair(ctx, *file, *out); });
}

}  // namespace tritonz::cli
