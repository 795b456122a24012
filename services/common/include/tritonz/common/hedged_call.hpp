#pragma once
// A call whose answer is sometimes late for a reason that an independent second try escapes: a
// fresh `tritonz arm` over a lossy tether waits a whole second whenever one endpoint announcement
// is lost (Fast DDS 2.9 repeats them once a second), while a second participant, discovering the
// vehicle on its own, is usually answered within a few hundred milliseconds. So: start the first
// try; while no try has settled, start another every `hedge_after` (up to `tries`); the first
// settled result wins. When every try ends unsettled, the first try's result is returned (or
// its exception rethrown: a try that throws has ended unsettled). Every try is told to stop
// (`stop` turns true) and is joined before this returns.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace tritonz {

template <class Result>
Result hedged_call(const std::function<Result(int try_index, const std::atomic<bool>& stop)>& attempt,
                   const std::function<bool(const Result&)>& settled, std::chrono::nanoseconds hedge_after,
                   int tries = 2) {
    struct Ending {  // of one try: its result, or what it threw
        std::optional<Result> result;
        std::exception_ptr error;
        bool ended() const { return result || error; }
    };
    std::mutex mutex;
    std::condition_variable cv;
    std::vector<Ending> endings(static_cast<std::size_t>(std::max(1, tries)));
    std::atomic<bool> stop{false};
    std::vector<std::thread> threads;
    const auto launch = [&] {
        const int i = static_cast<int>(threads.size());
        threads.emplace_back([&, i] {
            Ending e;
            try {
                e.result = attempt(i, stop);
            } catch (...) {
                e.error = std::current_exception();
            }
            {
                std::lock_guard lock(mutex);
                endings[static_cast<std::size_t>(i)] = std::move(e);
            }
            cv.notify_all();
        });
    };
    launch();
    auto next_try = std::chrono::steady_clock::now() + hedge_after;
    std::size_t chosen = 0;
    std::unique_lock lock(mutex);
    for (;;) {
        bool all_ended = true;
        bool settled_one = false;
        for (std::size_t i = 0; i < threads.size() && !settled_one; ++i) {
            all_ended = all_ended && endings[i].ended();
            if (endings[i].result && settled(*endings[i].result)) {
                chosen = i;
                settled_one = true;
            }
        }
        // Every try ran out unsettled (their deadline is shared): no point in another; the first's.
        if (settled_one || all_ended) {
            break;
        }
        if (threads.size() < endings.size()) {
            if (std::chrono::steady_clock::now() >= next_try) {
                lock.unlock();
                launch();
                lock.lock();
                next_try += hedge_after;
                continue;
            }
            cv.wait_until(lock, next_try);
        } else {
            cv.wait(lock);
        }
    }
    lock.unlock();
    stop = true;
    for (auto& t : threads) {
        t.join();
    }
    if (endings[chosen].error) {
        std::rethrow_exception(endings[chosen].error);
    }
    return std::move(*endings[chosen].result);
}

}  // namespace tritonz
