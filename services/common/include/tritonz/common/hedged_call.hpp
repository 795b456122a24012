#pragma once
// A call whose answer is sometimes late for a reason that an independent second try escapes: a
// fresh `tritonz arm` over a lossy tether waits a whole second whenever one endpoint announcement
// is lost (Fast DDS 2.9 repeats them once a second), while a second participant, discovering the
// vehicle on its own, is usually answered within a few hundred milliseconds. So: start the first
// try; while no try has settled, start another every `hedge_after` (up to `tries`); the first
// settled result wins. When every try ends unsettled, the first try's result is returned. Every
// try is told to stop (`stop` turns true) and is joined before this returns.

#include <atomic>
#include <chrono>
#include <condition_variable>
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
    std::mutex mutex;
    std::condition_variable cv;
    std::vector<std::optional<Result>> results(static_cast<std::size_t>(std::max(1, tries)));
    std::atomic<bool> stop{false};
    std::vector<std::thread> threads;
    const auto launch = [&] {
        const int i = static_cast<int>(threads.size());
        threads.emplace_back([&, i] {
            Result r = attempt(i, stop);
            {
                std::lock_guard lock(mutex);
                results[static_cast<std::size_t>(i)] = std::move(r);
            }
            cv.notify_all();
        });
    };
    launch();
    auto next_try = std::chrono::steady_clock::now() + hedge_after;
    std::optional<Result> chosen;
    std::unique_lock lock(mutex);
    for (;;) {
        bool all_ended = true;
        for (std::size_t i = 0; i < threads.size() && !chosen; ++i) {
            if (!results[i]) {
                all_ended = false;
            } else if (settled(*results[i])) {
                chosen = results[i];
            }
        }
        if (chosen) {
            break;
        }
        if (all_ended) {  // every try ran out unsettled (their deadline is shared): no point in another
            chosen = results[0];
            break;
        }
        if (threads.size() < results.size()) {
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
    return *chosen;
}

}  // namespace tritonz
