#include "tritonz/common/fatal.hpp"

#include <signal.h>
#include <string.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>

namespace tritonz {

namespace {

struct Hook {
    std::atomic<bool> taken{false};  // claimed first, so a handler never sees fn with another's arg
    std::atomic<FatalHook> fn{nullptr};
    std::atomic<void*> arg{nullptr};
};
std::array<Hook, 8> g_hooks;
char g_program[64] = "tritonz";
constexpr std::array<int, 5> kFatalSignals{SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};

void write_text(const char* s) noexcept {
    const ssize_t rc = ::write(STDERR_FILENO, s, strlen(s));
    (void)rc;
}

void on_fatal_signal(int sig) {
    // SA_RESETHAND has restored the default action: re-raising below ends the process by `sig`.
    write_text(g_program);
    write_text(": fatal signal ");
    write_text(sigabbrev_np(sig) != nullptr ? sigabbrev_np(sig) : "?");
    write_text(" (");
    write_text(sigdescr_np(sig) != nullptr ? sigdescr_np(sig) : "?");
    write_text("); making outputs safe and exiting\n");
    run_fatal_hooks();
    raise(sig);
}

void on_terminate() {
    std::string what = "no active exception";
    if (auto e = std::current_exception()) {
        try {
            std::rethrow_exception(e);
        } catch (const std::exception& ex) {
            what = std::string("uncaught exception: ") + ex.what();
        } catch (...) {
            what = "uncaught exception of unknown type";
        }
    }
    std::fprintf(stderr, "%s: terminate called (%s); making outputs safe and exiting\n", g_program, what.c_str());
    std::fflush(stderr);
    run_fatal_hooks();
    // abort() raises SIGABRT; its handler would run the hooks twice and print a second line.
    signal(SIGABRT, SIG_DFL);
    std::abort();
}

}  // namespace

void install_fatal_handlers(const std::string& program) {
    snprintf(g_program, sizeof(g_program), "%s", program.c_str());
    std::set_terminate(on_terminate);
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND | SA_NODEFER;
    for (const int sig : kFatalSignals) {
        sigaction(sig, &sa, nullptr);
    }
}

bool add_fatal_hook(FatalHook hook, void* arg) {
    for (auto& h : g_hooks) {
        bool expected = false;
        if (h.taken.compare_exchange_strong(expected, true)) {
            h.arg.store(arg);
            h.fn.store(hook);
            return true;
        }
    }
    return false;
}

void remove_fatal_hook(FatalHook hook, void* arg) {
    for (auto& h : g_hooks) {
        if (h.fn.load() == hook && h.arg.load() == arg) {
            h.fn.store(nullptr);
            h.taken.store(false);
        }
    }
}

ScopedFatalHook::ScopedFatalHook(FatalHook hook, void* arg) : hook_(hook), arg_(arg) {
    if (!add_fatal_hook(hook, arg)) {
        throw std::runtime_error("no free fatal-signal hook (at most 8 per process)");
    }
}

ScopedFatalHook::~ScopedFatalHook() { remove_fatal_hook(hook_, arg_); }

void run_fatal_hooks() noexcept {
    for (auto& h : g_hooks) {
        if (const FatalHook fn = h.fn.load()) {
            fn(h.arg.load());
        }
    }
}

}  // namespace tritonz
