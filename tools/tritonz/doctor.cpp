// tritonz doctor: on the Pi before a first dive, each configured device, the clock, the data
// space in force and the keys, one line each with what to do (doctor.hpp). Exit 1 on a failure.
#include <sys/timex.h>

#include <filesystem>
#include <iostream>

#include "context.hpp"
#include "doctor.hpp"
#include "tritonz/runtime/shipped_files.hpp"

namespace tritonz::cli {

void add_doctor(CLI::App& app, Context& ctx) {
    auto dir = std::make_shared<std::string>(std::filesystem::path(shipped_config("propulsion.yaml")).parent_path().string());
    auto* cmd = app.add_subcommand("doctor", "check this host before a dive: devices, clock, data space, keys");
    cmd->add_option("--config-dir", *dir, "where the services' configs are")->capture_default_str();
    cmd->callback([&ctx, dir] {
        DoctorInput in;
        in.config_dir = *dir;
        in.dds = ctx.dds;
        timex tx{};
        const int state = ::adjtimex(&tx);
        in.clock.synchronised = state != TIME_ERROR && !(tx.status & STA_UNSYNC);
        in.clock.now = std::time(nullptr);
        const auto findings = run_doctor(in, *linux_probe());
        std::cout << render_findings(findings);
        ctx.exit_code = any_failed(findings) ? 1 : 0;
    });
}

}  // namespace tritonz::cli
