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
    std::mutex mutex;
    std::condition_variable cv;
    std::vector<std::optional<Result>> results(static_cast<std::size_t>(std::max(1, tries)));
    std::vector<std::exception_ptr> errors(results.size());
    std::vector<bool> ended(results.size(), false);
    std::atomic<bool> stop{false};
    std::vector<std::thread> threads;
    const auto launch = [&] {
        const int i = static_cast<int>(threads.size());
        threads.emplace_back([&, i] {
            const auto k = static_cast<std::size_t>(i);
            std::optional<Result> r;
            std::exception_ptr e;
            try {
                r = attempt(i, stop);
            } catch (...) {
                e = std::current_exception();
            }
            {
                std::lock_guard lock(mutex);
                results[k] = std::move(r);
                errors[k] = e;
                ended[k] = true;
            }
            cv.notify_all();
        });
    };
    launch();
    auto next_try = std::chrono::steady_clock::now() + hedge_after;
    std::optional<Result> chosen;
    std::exception_ptr error;
    std::unique_lock lock(mutex);
    for (;;) {
        bool all_ended = true;
        for (std::size_t i = 0; i < threads.size() && !chosen; ++i) {
            if (!ended[i]) {
                all_ended = false;
            } else if (results[i] && settled(*results[i])) {
                chosen = results[i];
            }
        }
        if (chosen) {
            break;
        }
        if (all_ended) {  // every try ran out unsettled (their deadline is shared): no point in another
            chosen = results[0];
            error = errors[0];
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
    if (error) {
        std::rethrow_exception(error);
    }
    return *chosen;
}

}  // namespace tritonz
