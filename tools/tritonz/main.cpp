// tritonz: the topside command line, `tritonz <noun> <verb>`.
#include "context.hpp"
#include "tritonz/runtime/cli_options.hpp"
#include "tritonz/runtime/message_codec.hpp"

namespace tritonz::cli {

const AnyTopic* topic_or_explain(Context& ctx, const std::string& name) {
    // ROS 2 habit: "/pilot/command" names the same topic.
    if (const AnyTopic* t = find_topic(!name.empty() && name.front() == '/' ? name.substr(1) : name)) {
        return t;
    }
    std::string known;
    for (const auto& t : all_topics()) {
        known += (known.empty() ? "" : ", ") + std::string(t->name());
    }
    fail(ctx, "unknown topic '" + name + "'; the TritonZ topics are: " + known);
    return nullptr;
}

}  // namespace tritonz::cli

int main(int argc, char** argv) {
    tritonz::ShutdownSignal shutdown;
    tritonz::cli::Context ctx;
    ctx.shutdown = &shutdown;
    try {
        ctx.dds = tritonz::DdsOptions::from_environment();
    } catch (const std::exception& e) {
        std::cerr << "tritonz: " << e.what() << "\n";
        return tritonz::kExitUsage;
    }
    ctx.dds.participant_name = "tritonz-cli";
    // The CLI's output is for people; Fast DDS warnings about e.g. deadlines would clutter it.
    tritonz::dds_log_errors_only();

    CLI::App app{"tritonz: topside tools for the TritonZ ROV data space"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("tritonz ") + TRITONZ_VERSION);
    tritonz::add_dds_options(app, ctx.dds);
    // Global options may come after the verb too (`tritonz topic list --vehicle rov2`).
    app.fallthrough();

    auto* topic = app.add_subcommand("topic", "inspect and drive DDS topics");
    topic->require_subcommand(1);
    topic->fallthrough();
    tritonz::cli::add_topic_list(*topic, ctx);
    tritonz::cli::add_topic_info(*topic, ctx);
    tritonz::cli::add_topic_type(*topic, ctx);
    tritonz::cli::add_topic_echo(*topic, ctx);
    tritonz::cli::add_topic_hz(*topic, ctx);
    tritonz::cli::add_topic_pub(*topic, ctx);
    tritonz::cli::add_arm(app, ctx);
    tritonz::cli::add_disarm(app, ctx);
    tritonz::cli::add_gripper(app, ctx);
    tritonz::cli::add_mode(app, ctx);
    tritonz::cli::add_status(app, ctx);
    tritonz::cli::add_teleop(app, ctx);
    tritonz::cli::add_trial(app, ctx);
    tritonz::cli::add_handheld(app, ctx);
    tritonz::cli::add_keys(app, ctx);
    tritonz::cli::add_mcu_emulator(app, ctx);
    tritonz::cli::add_web(app, ctx);
    auto* video = app.add_subcommand("video", "the camera's frames: save them, or view them in a window");
    video->require_subcommand(1);
    tritonz::cli::add_video_save(*video, ctx);
    tritonz::cli::add_video_view(*video, ctx);

    try {
        app.parse(argc, argv);
    } catch (const CLI::RequiredError& e) {
        // A missing or unknown verb: name it and the verbs there are, at the level it was given.
        const CLI::App* level = &app;
        while (!level->get_subcommands().empty()) {
            level = level->get_subcommands().front();
        }
        if (level->get_subcommands({}).empty()) {
            return tritonz::usage_exit(app, e);
        }
        std::string verbs;
        for (const auto* sub : level->get_subcommands({})) {
            verbs += (verbs.empty() ? "" : ", ") + sub->get_name();
        }
        const auto rest = app.remaining();
        std::cerr << "tritonz: " << (rest.empty() ? std::string("a verb is needed") : "unknown verb '" + rest.front() + "'")
                  << "; the verbs here are: " << verbs << "\n";
        return tritonz::kExitUsage;
    } catch (const CLI::ParseError& e) {
        return tritonz::usage_exit(app, e);
    } catch (const tritonz::ValueError& e) {
        return tritonz::cli::fail(ctx, e.what());
    } catch (const std::exception& e) {
        return tritonz::cli::fail(ctx, e.what());
    }
    return ctx.exit_code;
}
