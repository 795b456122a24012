#include "tritonz/runtime/shipped_files.hpp"

#include <filesystem>
#include <system_error>

#ifndef TRITONZ_DEPLOY_DIR
#define TRITONZ_DEPLOY_DIR "/usr/share/tritonz"
#endif
#ifndef TRITONZ_INSTALLED_CONFIG_DIR
#define TRITONZ_INSTALLED_CONFIG_DIR "/etc/tritonz"
#endif

namespace tritonz {

namespace {

namespace fs = std::filesystem;

// <prefix>/share/tritonz beside <prefix>/bin/<this binary>, when it is there.
const fs::path& installed_share_dir() {
    static const fs::path dir = [] {
        std::error_code ec;
        const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
        if (ec) return fs::path{};
        const fs::path share = exe.parent_path().parent_path() / "share" / "tritonz";
        return fs::is_directory(share / "profiles", ec) ? share : fs::path{};
    }();
    return dir;
}

}  // namespace

std::string shipped_profile(const std::string& name) {
    const fs::path& share = installed_share_dir();
    return ((share.empty() ? fs::path(TRITONZ_DEPLOY_DIR) : share) / "profiles" / (name + ".xml")).string();
}

std::string shipped_config(const std::string& file) {
    if (installed_share_dir().empty()) {
        return (fs::path(TRITONZ_DEPLOY_DIR) / "config" / file).string();
    }
    return (fs::path(TRITONZ_INSTALLED_CONFIG_DIR) / file).string();
}

}  // namespace tritonz
