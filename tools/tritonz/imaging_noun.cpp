#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "cli_main.hpp"

namespace tritonz::cli {

void add_imaging_noun(CLI::App& app, Context& ctx, const std::string& noun, const std::string& description, char** argv) {
    auto* cmd = app.add_subcommand(noun, description);
    // Everything after the noun, --help included, is tritonz-imaging's to parse.
    cmd->prefix_command();
    cmd->allow_extras();
    cmd->set_help_flag();
    cmd->fallthrough(false);
    cmd->callback([&ctx, argv, noun] { exec_sibling(ctx, "tritonz-imaging", argv, noun); });
}

void exec_sibling(Context& ctx, const std::string& executable, char** argv, const std::string& verbs) {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    const auto path = (ec ? std::filesystem::path(argv[0]).parent_path() : self.parent_path()) / executable;
    execv(path.c_str(), argv);
    fail(ctx, "cannot run " + path.string() + ": " + std::strerror(errno) + " (it is built and installed with tritonz; `tritonz " +
                  verbs + "` is there)");
}

}  // namespace tritonz::cli
