#pragma once
// What every `tritonz` verb shares: the data-space options and the Ctrl-C flag. Each verb file
// registers its subcommand and sets `exit_code`.

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>

#include "tritonz/common/shutdown.hpp"
#include "tritonz/runtime/cli_options.hpp"
#include "tritonz/runtime/participant.hpp"
#include "tritonz/runtime/topic_registry.hpp"
#include "topside_config.hpp"

#include <fmt/format.h>

namespace tritonz::cli {

struct Context {
    DdsOptions dds;
    // Where each data-space setting came from (topside.yaml, the environment), and the file read.
    SettingSources sources;
    std::string topside_file;
    ShutdownSignal* shutdown = nullptr;
    int exit_code = 0;
};

// Plain-sentence failure: printed as one line on stderr, exit status 1.
inline int fail(Context& ctx, const std::string& message) {
    std::cerr << "tritonz: " << message << "\n";
    ctx.exit_code = 1;
    return 1;
}

// A usage error found after parsing (options that go together): one line, exit status 2, as
// CLI11's own usage errors.
inline int usage_fail(Context& ctx, const std::string& message) {
    std::cerr << "tritonz: " << message << "\n";
    ctx.exit_code = kExitUsage;
    return kExitUsage;
}

// The contract topic called `name`, or nullptr after telling the user which names exist.
const AnyTopic* topic_or_explain(Context& ctx, const std::string& name);

void add_topic_list(CLI::App& topic, Context& ctx);
void add_topic_info(CLI::App& topic, Context& ctx);
void add_topic_type(CLI::App& topic, Context& ctx);
void add_topic_echo(CLI::App& topic, Context& ctx);
void add_topic_hz(CLI::App& topic, Context& ctx);
void add_topic_pub(CLI::App& topic, Context& ctx);
void add_arm(CLI::App& app, Context& ctx);
void add_keys(CLI::App& app, Context& ctx);
void add_gripper(CLI::App& app, Context& ctx);
void add_disarm(CLI::App& app, Context& ctx);
void add_mode(CLI::App& app, Context& ctx);
void add_status(CLI::App& app, Context& ctx);
void add_trial(CLI::App& app, Context& ctx);
void add_trial_holds(CLI::App& trial, Context& ctx);
void add_handheld(CLI::App& app, Context& ctx);
void add_mcu_emulator(CLI::App& app, Context& ctx);
void add_web(CLI::App& app, Context& ctx);
void add_video_save(CLI::App& video, Context& ctx);
void add_video_view(CLI::App& video, Context& ctx);
void add_record(CLI::App& app, Context& ctx);
void add_play(CLI::App& app, Context& ctx);
void add_bag_info(CLI::App& bag, Context& ctx);
void add_bag_export(CLI::App& bag, Context& ctx);
void add_bag_plot(CLI::App& bag, Context& ctx);
void add_bag_repair(CLI::App& bag, Context& ctx);
void add_config(CLI::App& app, Context& ctx);
void add_doctor(CLI::App& app, Context& ctx);

}  // namespace tritonz::cli
