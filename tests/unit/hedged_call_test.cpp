// hedged_call: a second try only when the first has not settled in time, the first settled
// result wins, and no try outlives the call.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "tritonz/common/hedged_call.hpp"

namespace tritonz {
namespace {

using namespace std::chrono_literals;

bool is_answer(const std::string& r) { return r.rfind("answer", 0) == 0; }

void wait_for_stop(const std::atomic<bool>& stop) {
    while (!stop) {
        std::this_thread::sleep_for(1ms);
    }
}

TEST(HedgedCall, AFirstAnswerInTimeStartsNoSecondTry) {
    std::atomic<int> tries{0};
    const auto r = hedged_call<std::string>(
        [&](int i, const std::atomic<bool>&) {
            ++tries;
            return "answer from " + std::to_string(i);
        },
        is_answer, 1h);
    EXPECT_EQ(r, "answer from 0");
    EXPECT_EQ(tries.load(), 1);
}

TEST(HedgedCall, ASlowFirstTryIsOvertakenThenStoppedAndJoined) {
    std::atomic<bool> first_ended{false};
    std::atomic<bool> first_saw_stop{false};
    const auto r = hedged_call<std::string>(
        [&](int i, const std::atomic<bool>& stop) -> std::string {
            if (i == 0) {
                wait_for_stop(stop);
                first_saw_stop = true;
                std::this_thread::sleep_for(20ms);  // slow to wind down: the call still waits for it
                first_ended = true;
                return "cancelled";
            }
            return "answer from 1";
        },
        is_answer, 1ms);
    EXPECT_EQ(r, "answer from 1");
    EXPECT_TRUE(first_saw_stop.load());
    EXPECT_TRUE(first_ended.load());
}

TEST(HedgedCall, AnUnsettledTryWaitsForTheOtherOne) {
    std::atomic<bool> second_ended{false};
    const auto r = hedged_call<std::string>(
        [&](int i, const std::atomic<bool>&) -> std::string {
            if (i == 1) {
                second_ended = true;
                return "no answer";  // gave up at once
            }
            while (!second_ended) {
                std::this_thread::sleep_for(1ms);
            }
            return "answer from 0";
        },
        is_answer, 1ms);
    EXPECT_EQ(r, "answer from 0");
}

TEST(HedgedCall, WhenEveryTryEndsUnsettledTheFirstTrysResultIsReturned) {
    const auto r = hedged_call<std::string>(
        [&](int i, const std::atomic<bool>&) -> std::string {
            if (i == 0) {
                std::this_thread::sleep_for(20ms);
            }
            return "no answer from " + std::to_string(i);
        },
        is_answer, 1ms);
    EXPECT_EQ(r, "no answer from 0");
}

TEST(HedgedCall, NoMoreTriesThanAsked) {
    std::atomic<int> tries{0};
    const auto r = hedged_call<std::string>(
        [&](int, const std::atomic<bool>&) -> std::string {
            ++tries;
            std::this_thread::sleep_for(30ms);
            return "no answer";
        },
        is_answer, 1ms, 3);
    EXPECT_EQ(r, "no answer");
    EXPECT_EQ(tries.load(), 3);
}

TEST(HedgedCall, TheFirstTrysExceptionIsRethrownWhenNoTrySettles) {
    EXPECT_THROW(hedged_call<std::string>(
                     [&](int i, const std::atomic<bool>&) -> std::string {
                         if (i == 0) {
                             std::this_thread::sleep_for(10ms);
                             throw std::runtime_error("bad profile");
                         }
                         return "no answer";
                     },
                     is_answer, 1ms),
                 std::runtime_error);
}

TEST(HedgedCall, ALaterTrysExceptionCountsAsUnsettled) {
    const auto r = hedged_call<std::string>(
        [&](int i, const std::atomic<bool>&) -> std::string {
            if (i == 1) {
                throw std::runtime_error("cannot open a second participant");
            }
            std::this_thread::sleep_for(20ms);
            return "answer from 0";
        },
        is_answer, 1ms);
    EXPECT_EQ(r, "answer from 0");
}

}  // namespace
}  // namespace tritonz
