// Every type of the contract, filled field by field, crosses DDS between two participants in
// this process and arrives equal. Also: its JSON form reads back into the same sample.
#include <gtest/gtest.h>

#include "../test_support.hpp"

#include <condition_variable>
#include <mutex>
#include <optional>

#include "sample_filler.hpp"
#include "tritonz/runtime/participant.hpp"

namespace tritonz {
namespace {

using namespace std::chrono_literals;

template <class Spec>
void round_trip(Participant& a, Participant& b, const Spec& spec) {
    using T = typename Spec::Type;
    std::mutex m;
    std::condition_variable cv;
    std::optional<T> got;
    auto reader = b.make_reader(spec, [&](const T& s) {
        std::lock_guard lock(m);
        got = s;
        cv.notify_all();
    });
    auto writer = a.make_writer(spec);
    T sent = testing::filled<T>();
    ASSERT_FALSE(sent == T{}) << spec.name;

    // Best-effort topics may drop a sample sent before discovery settles: resend until it lands.
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    std::unique_lock lock(m);
    while (!got && std::chrono::steady_clock::now() < deadline) {
        lock.unlock();
        writer.publish(sent);
        lock.lock();
        cv.wait_for(lock, 100ms, [&] { return got.has_value(); });
    }
    ASSERT_TRUE(got.has_value()) << "nothing arrived on " << spec.name;
    // The header is stamped on publish; the last stamped copy is what must have arrived, or an
    // earlier one of the same content.
    T expected = sent;
    expected.hdr(got->hdr());
    EXPECT_TRUE(*got == expected) << spec.name << "\nsent:     " << to_json(sent) << "\nreceived: " << to_json(*got);
    EXPECT_GE(got->hdr().seq(), 1u);
    EXPECT_GT(got->hdr().stamp_ns(), 0u);
}

TEST(RoundTrip, EveryTopicTypeCrossesDdsIntact) {
    DdsOptions o = DdsOptions::from_environment();
    o.vehicle = testing::unique_vehicle("roundtrip");
    Participant a(o);
    Participant b(o);
#define TRITONZ_ROUND_TRIP(id, ...) round_trip(a, b, topics::id);
    TRITONZ_TOPIC_LIST(TRITONZ_ROUND_TRIP)
#undef TRITONZ_ROUND_TRIP
}

template <class Spec>
void json_round_trip(const Spec& spec) {
    using T = typename Spec::Type;
    const T sent = testing::filled<T>();
    T back;
    apply_yaml(to_json(sent), back, std::string(spec.name));
    EXPECT_TRUE(back == sent) << spec.name << ": " << to_json(sent) << " -> " << to_json(back);
}

TEST(RoundTrip, JsonEchoOutputIsValidPubInput) {
#define TRITONZ_JSON_ROUND_TRIP(id, ...) \
    if (topics::id.name != topics::video_frame.name) json_round_trip(topics::id);
    TRITONZ_TOPIC_LIST(TRITONZ_JSON_ROUND_TRIP)
#undef TRITONZ_JSON_ROUND_TRIP
}

}  // namespace
}  // namespace tritonz
