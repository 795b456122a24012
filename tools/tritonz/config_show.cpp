// tritonz config show: the data-space settings in force and where each came from (topside.yaml,
// the environment, an option), so a laptop that reaches no vehicle can be asked why.
#include <iostream>

#include "context.hpp"

namespace tritonz::cli {

void add_config(CLI::App& app, Context& ctx) {
    auto* noun = app.add_subcommand("config", "the topside's settings: ~/.config/tritonz/topside.yaml, the environment, options");
    noun->require_subcommand(1);
    noun->fallthrough();
    auto* show = noun->add_subcommand("show", "each data-space setting in force and where it came from");
    CLI::App* root = &app;
    show->callback([&ctx, root] {
        SettingSources sources = ctx.sources;
        for (const char* option : {"--vehicle", "--domain", "--profiles"}) {
            if (root->count(option) > 0) {
                const std::string setting = std::string(option) == "--profiles" ? "profile" : std::string(option).substr(2);
                sources.from[setting] = std::string("option ") + option;
            }
        }
        std::cout << render_settings(ctx.dds, sources, ctx.topside_file);
        ctx.exit_code = 0;
    });
}

}  // namespace tritonz::cli
