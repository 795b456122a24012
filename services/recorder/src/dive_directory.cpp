#include "tritonz/recording/dive_directory.hpp"

#include <fmt/format.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>

namespace tritonz::recording {

namespace fs = std::filesystem;

std::uint64_t statvfs_free_bytes(const std::string& dir) {
    struct statvfs st {};
    if (::statvfs(dir.c_str(), &st) != 0) {
        return 0;
    }
    return static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
}

DiveDirectory::DiveDirectory(std::string dir, std::uint64_t floor_bytes, FloorPolicy policy, FreeBytes free_bytes)
    : dir_(std::move(dir)), floor_(floor_bytes), policy_(policy), free_(free_bytes ? std::move(free_bytes) : statvfs_free_bytes) {}

std::string DiveDirectory::next_file(std::int64_t realtime_ns) const {
    const std::time_t t = static_cast<std::time_t>(realtime_ns / 1'000'000'000);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
    for (int n = 0;; ++n) {
        const auto name = n == 0 ? fmt::format("dive-{}.mcap", stamp) : fmt::format("dive-{}-{}.mcap", stamp, n);
        const auto path = (fs::path(dir_) / name).string();
        std::error_code ec;
        if (!fs::exists(path, ec)) {
            return path;
        }
    }
}

std::vector<std::string> DiveDirectory::dives() const {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir_, ec)) {
        const auto name = e.path().filename().string();
        if (e.is_regular_file(ec) && name.rfind("dive-", 0) == 0 && e.path().extension() == ".mcap") {
            out.push_back(e.path().string());
        }
    }
    // dive-STAMP.mcap, then dive-STAMP-1.mcap, -2 ...: by stamp, then by that count (as text,
    // "-1" would sort before ".mcap").
    const auto key = [](const std::string& path) {
        auto stem = fs::path(path).stem().string();  // dive-20261222-062253[-N]
        long n = 0;
        if (const auto dash = stem.rfind('-'); dash != std::string::npos && stem.size() - dash <= 4 && dash > 14) {
            n = std::strtol(stem.c_str() + dash + 1, nullptr, 10);
            stem.resize(dash);
        }
        return std::pair{stem, n};
    };
    std::sort(out.begin(), out.end(), [&](const std::string& a, const std::string& b) { return key(a) < key(b); });
    return out;
}

FloorDecision DiveDirectory::keep_floor(const std::string& current) {
    FloorDecision d;
    auto free = free_(dir_);
    if (free >= floor_) {
        return d;
    }
    if (policy_ == FloorPolicy::DeleteOldest) {
        for (const auto& f : dives()) {
            if (f == current) {
                continue;
            }
            std::error_code ec;
            if (fs::remove(f, ec)) {
                d.deleted.push_back(f);
            }
            free = free_(dir_);
            if (free >= floor_) {
                return d;
            }
        }
    }
    d.may_record = false;
    d.reason = fmt::format("free space {:.0f} MB on {} is below the floor of {:.0f} MB{}", static_cast<double>(free) / 1e6, dir_, static_cast<double>(floor_) / 1e6,
                           policy_ == FloorPolicy::DeleteOldest ? " with no older dive left to remove" : "");
    return d;
}

}  // namespace tritonz::recording
