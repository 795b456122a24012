#pragma once
// The vehicle's dive files in one directory, and the free-space floor that keeps the SD card
// from filling: the oldest dives go first, or recording stops, as the config says.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tritonz::recording {

enum class FloorPolicy { DeleteOldest, Stop };

struct FloorDecision {
    bool may_record = true;
    std::vector<std::string> deleted;  // the dive files removed to get above the floor
    std::string reason;                // why recording stops ("" while it may go on)
};

class DiveDirectory {
public:
    // free_bytes(dir): what the file system has left; statvfs by default, a fake in tests.
    using FreeBytes = std::function<std::uint64_t(const std::string& dir)>;
    DiveDirectory(std::string dir, std::uint64_t floor_bytes, FloorPolicy policy, FreeBytes free_bytes = {});

    // A new file's name: dive-YYYYmmdd-HHMMSS[-N].mcap in UTC, never one that exists.
    std::string next_file(std::int64_t realtime_ns) const;
    // The dive files, oldest first (by name: the stamp sorts).
    std::vector<std::string> dives() const;
    // Keeps the floor: under it, removes the oldest dives (never `current`) until above it, or
    // says recording must stop.
    FloorDecision keep_floor(const std::string& current);
    std::uint64_t free_bytes() const { return free_(dir_); }
    const std::string& dir() const { return dir_; }

private:
    std::string dir_;
    std::uint64_t floor_;
    FloorPolicy policy_;
    FreeBytes free_;
};

std::uint64_t statvfs_free_bytes(const std::string& dir);  // 0 when the directory cannot be asked

}  // namespace tritonz::recording
