#pragma once
// SIGINT / SIGTERM become a flag that main loops wait on. The signals are blocked in every thread
// and taken by one watcher thread with sigwait, so no logic ever runs inside a signal handler.

#include <chrono>

namespace tritonz {

class ShutdownSignal {
public:
    // Call first in main, before any thread (DDS or ours) is started, so all inherit the mask.
    ShutdownSignal();
    ~ShutdownSignal();
    ShutdownSignal(const ShutdownSignal&) = delete;
    ShutdownSignal& operator=(const ShutdownSignal&) = delete;

    bool requested() const;
    // True when shutdown was requested before the timeout ran out.
    bool wait_for(std::chrono::nanoseconds timeout) const;
    void request();
    int signal_number() const;  // 0 when requested in code
};

}  // namespace tritonz
