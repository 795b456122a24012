#pragma once
#include <cstdint>

namespace tritonz {

// CPU use of this process since the previous call (percent of one core) and its resident memory,
// read from /proc, for system/health.
class ProcessStats {
public:
    ProcessStats();
    double cpu_percent();
    static std::uint64_t rss_bytes();

private:
    double last_cpu_s_;
    double last_wall_s_;
};

}  // namespace tritonz
