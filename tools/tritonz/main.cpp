// tritonz: the topside command line, `tritonz <noun> <verb>`.
#include "cli_main.hpp"

int main(int argc, char** argv) {
    return tritonz::cli::run_cli(argc, argv, [argv](CLI::App& app, tritonz::cli::Context& ctx) {
        using namespace tritonz::cli;
        auto* topic = app.add_subcommand("topic", "inspect and drive DDS topics");
        topic->require_subcommand(1);
        topic->fallthrough();
        add_topic_list(*topic, ctx);
        add_topic_info(*topic, ctx);
        add_topic_type(*topic, ctx);
        add_topic_echo(*topic, ctx);
        add_topic_hz(*topic, ctx);
        add_topic_pub(*topic, ctx);
        add_arm(app, ctx);
        add_disarm(app, ctx);
        add_gripper(app, ctx);
        add_mode(app, ctx);
        add_status(app, ctx);
        add_teleop(app, ctx, argv);
        add_imaging_noun(app, ctx, "trial", kTrialDescription, argv);
        add_handheld(app, ctx);
        add_keys(app, ctx);
        add_mcu_emulator(app, ctx);
        add_web(app, ctx);
        add_imaging_noun(app, ctx, "video", kVideoDescription, argv);
        add_record(app, ctx);
        add_play(app, ctx);
        add_config(app, ctx);
        add_doctor(app, ctx);
        add_imaging_noun(app, ctx, "bag", kBagDescription, argv);
    });
}
