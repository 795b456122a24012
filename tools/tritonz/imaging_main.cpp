// tritonz-imaging: the verbs of `tritonz` that draw or decode pictures with OpenCV (`tritonz`
// hands them over by exec; see cli_main.hpp).
#include "cli_main.hpp"

int main(int argc, char** argv) {
    return tritonz::cli::run_cli(argc, argv, [](CLI::App& app, tritonz::cli::Context& ctx) {
        using namespace tritonz::cli;
        add_trial(app, ctx);
        auto* video = app.add_subcommand("video", kVideoDescription);
        video->require_subcommand(1);
        add_video_save(*video, ctx);
        add_video_view(*video, ctx);
        auto* bag = app.add_subcommand("bag", kBagDescription);
        bag->require_subcommand(1);
        add_bag_info(*bag, ctx);
        add_bag_export(*bag, ctx);
        add_bag_plot(*bag, ctx);
        add_bag_repair(*bag, ctx);
    });
}
