#pragma once
// A service must never die silently. install_fatal_handlers makes an uncaught exception
// (std::terminate) and a fatal signal (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT: e.g. an assertion
// inside Fast DDS) print one line naming the cause before the process ends, and first runs the
// hooks registered here: async-signal-safe code that leaves hardware safe (neutral pulses written
// with write(2) to an already open device). The process then dies of the same signal, so a
// supervisor (systemd) sees the real cause.

#include <string>

namespace tritonz {

void install_fatal_handlers(const std::string& program);

// `hook(arg)` runs inside a signal handler: only async-signal-safe calls (write, no malloc, no
// locks). At most 8 hooks; returns false when full.
using FatalHook = void (*)(void* arg) noexcept;
bool add_fatal_hook(FatalHook hook, void* arg);
void remove_fatal_hook(FatalHook hook, void* arg);

// Runs the hooks, as a fatal signal would; for tests and for the terminate handler.
void run_fatal_hooks() noexcept;

// A hook registered for the lifetime of an object. Throws std::runtime_error when all 8 are taken.
class ScopedFatalHook {
public:
    ScopedFatalHook(FatalHook hook, void* arg);
    ~ScopedFatalHook();
    ScopedFatalHook(const ScopedFatalHook&) = delete;
    ScopedFatalHook& operator=(const ScopedFatalHook&) = delete;

private:
    FatalHook hook_;
    void* arg_;
};

}  // namespace tritonz
