#include "tritonz/common/shutdown.hpp"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace tritonz {

namespace {
std::mutex g_mutex;
std::condition_variable g_cv;
bool g_requested = false;
std::atomic<int> g_signal{0};
std::thread g_watcher;
sigset_t g_set;
}  // namespace

ShutdownSignal::ShutdownSignal() {
    sigemptyset(&g_set);
    sigaddset(&g_set, SIGINT);
    sigaddset(&g_set, SIGTERM);
    sigaddset(&g_set, SIGUSR2);  // private wake-up for the destructor
    pthread_sigmask(SIG_BLOCK, &g_set, nullptr);
    g_watcher = std::thread([] {
        for (;;) {
            int sig = 0;
            if (sigwait(&g_set, &sig) != 0) {
                continue;
            }
            if (sig == SIGUSR2) {
                return;
            }
            g_signal = sig;
            {
                std::lock_guard lock(g_mutex);
                g_requested = true;
            }
            g_cv.notify_all();
        }
    });
}

ShutdownSignal::~ShutdownSignal() {
    pthread_kill(g_watcher.native_handle(), SIGUSR2);
    g_watcher.join();
}

bool ShutdownSignal::requested() const {
    std::lock_guard lock(g_mutex);
    return g_requested;
}

bool ShutdownSignal::wait_for(std::chrono::nanoseconds timeout) const {
    std::unique_lock lock(g_mutex);
    return g_cv.wait_for(lock, timeout, [] { return g_requested; });
}

void ShutdownSignal::request() {
    {
        std::lock_guard lock(g_mutex);
        g_requested = true;
    }
    g_cv.notify_all();
}

int ShutdownSignal::signal_number() const { return g_signal; }

}  // namespace tritonz
