#include "cli_main.hpp"

#include <cstdlib>

#include "tritonz/common/logging.hpp"
#include "tritonz/runtime/cli_options.hpp"
#include "tritonz/runtime/message_codec.hpp"
#include "topside_config.hpp"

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

int run_cli(int argc, char** argv, const std::function<void(CLI::App&, Context&)>& add_verbs) {
    ShutdownSignal shutdown;
    Context ctx;
    ctx.shutdown = &shutdown;
    try {
        const TopsideConfig topside = TopsideConfig::find();
        ctx.topside_file = topside.origin;
        ctx.dds = topside_options(topside, ctx.sources);
    } catch (const std::exception& e) {
        std::cerr << "tritonz: " << e.what() << "\n";
        return kExitUsage;
    }
    ctx.dds.participant_name = "tritonz-cli";
    // The CLI's output is for people; Fast DDS warnings about e.g. deadlines would clutter it.
    dds_log_errors_only();
    // TRITONZ_LOG_LEVEL=debug shows the libraries' debug lines (e.g. where a request's time went).
    if (const char* level = std::getenv("TRITONZ_LOG_LEVEL"); level != nullptr && *level != '\0') {
        try {
            init_logging("tritonz", level);
        } catch (const std::exception& e) {
            std::cerr << "tritonz: TRITONZ_LOG_LEVEL: " << e.what() << "\n";
            return kExitUsage;
        }
    }

    CLI::App app{"tritonz: topside tools for the TritonZ ROV data space", "tritonz"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("tritonz ") + TRITONZ_VERSION);
    add_dds_options(app, ctx.dds);
    // Global options may come after the verb too (`tritonz topic list --vehicle rov2`).
    app.fallthrough();
    add_verbs(app, ctx);
    // Each verb's participant says which it is ("tritonz-teleop", "tritonz-topic-pub"): what
    // propulsion shows as the writer in control and `topic info` as each writer's process.
    const std::function<void(CLI::App&, const std::string&)> name_verbs = [&](CLI::App& level, const std::string& prefix) {
        for (auto* sub : level.get_subcommands({})) {
            const std::string name = prefix + "-" + sub->get_name();
            sub->preparse_callback([&ctx, name](std::size_t) { ctx.dds.participant_name = name; });
            name_verbs(*sub, name);
        }
    };
    name_verbs(app, "tritonz");

    try {
        app.parse(argc, argv);
    } catch (const CLI::RequiredError& e) {
        // A missing or unknown verb: name it and the verbs there are, at the level it was given.
        const CLI::App* level = &app;
        while (!level->get_subcommands().empty()) {
            level = level->get_subcommands().front();
        }
        if (level->get_subcommands({}).empty()) {
            return usage_exit(app, e, "tritonz");
        }
        std::string verbs;
        for (const auto* sub : level->get_subcommands({})) {
            verbs += (verbs.empty() ? "" : ", ") + sub->get_name();
        }
        const auto rest = app.remaining();
        std::cerr << "tritonz: " << (rest.empty() ? std::string("a verb is needed") : "unknown verb '" + rest.front() + "'")
                  << "; the verbs here are: " << verbs << "\n";
        return kExitUsage;
    } catch (const CLI::ParseError& e) {
        return usage_exit(app, e, "tritonz");
    } catch (const ValueError& e) {
        return fail(ctx, e.what());
    } catch (const std::exception& e) {
        return fail(ctx, e.what());
    }
    return ctx.exit_code;
}

}  // namespace tritonz::cli
