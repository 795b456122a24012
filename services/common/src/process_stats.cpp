#include "tritonz/common/process_stats.hpp"

#include <time.h>
#include <unistd.h>

#include <fstream>

namespace tritonz {

namespace {
double seconds_of(clockid_t id) {
    timespec ts{};
    clock_gettime(id, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
}  // namespace

ProcessStats::ProcessStats()
    : last_cpu_s_(seconds_of(CLOCK_PROCESS_CPUTIME_ID)), last_wall_s_(seconds_of(CLOCK_MONOTONIC)) {}

double ProcessStats::cpu_percent() {
    const double cpu = seconds_of(CLOCK_PROCESS_CPUTIME_ID);
    const double wall = seconds_of(CLOCK_MONOTONIC);
    const double dw = wall - last_wall_s_;
    const double pct = dw > 0 ? 100.0 * (cpu - last_cpu_s_) / dw : 0.0;
    last_cpu_s_ = cpu;
    last_wall_s_ = wall;
    return pct;
}

std::uint64_t ProcessStats::rss_bytes() {
    std::ifstream statm("/proc/self/statm");
    std::uint64_t size = 0;
    std::uint64_t resident = 0;
    statm >> size >> resident;
    return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

}  // namespace tritonz
