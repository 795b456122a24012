#include "request_verb.hpp"

#include <iostream>

#include <spdlog/spdlog.h>

#include "tritonz/common/hedged_call.hpp"

namespace tritonz::cli {

namespace {
// A fresh process must discover the vehicle first; over a lossy tether one lost endpoint
// announcement costs a second (Fast DDS 2.9 repeats them once a second). Each time this long
// passes without an answer, another participant (discovering on its own) sends the same
// request, same id, up to kParticipants; propulsion applies it once. Over a healthy link the
// first is answered well within it. Not with DDS Security: Fast DDS 2.9's tritonz-propulsion
// aborted on an assertion (SecurityManager::encode_rtps_message, `receiving_list.size() > 0`)
// after 27 hedged secure requests on loopback, and never in 60 without.
constexpr auto kNextParticipantAfter = std::chrono::milliseconds(450);
constexpr int kParticipants = 3;

bool settled(const RequestResult& r) {
    using Outcome = RequestResult::Outcome;
    return r.outcome != Outcome::NoPropulsion && r.outcome != Outcome::NoAnswer;
}

bool cancelled(const Context& ctx) { return ctx.shutdown != nullptr && ctx.shutdown->requested(); }

RequestResult hedged_request(Context& ctx, const PilotRequest& req, Duration timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    return hedged_call<RequestResult>(
        [&](int, const std::atomic<bool>& stop) {
            Participant p(ctx.dds);
            PilotClient pilot(p, msg::PILOT_SOURCE_TOPSIDE, "tritonz-cli");
            const auto left = std::chrono::duration_cast<Duration>(deadline - std::chrono::steady_clock::now());
            return pilot.request(req, std::max(Duration{0}, left), [&] { return stop.load() || cancelled(ctx); });
        },
        settled, kNextParticipantAfter, kParticipants);
}

// A secure bring-up that has not reached propulsion in this long is most likely stuck: over ten
// minutes at 20 % loss, one address, 277 of 284 attempts reached it within 3.9 s, 2 in 5.0 and
// 6.1 s, and 5 not in 8 s (authenticated, then propulsion/arm never matched). A fresh
// participant, one at a time (parallel secure participants tripped an assertion in Fast DDS 2.9,
// above), gets the rest of kSecureBringUp.
constexpr auto kSecureAttempt = std::chrono::seconds(4);

RequestResult secure_request(Context& ctx, const std::string& verb, const PilotRequest& req, Duration timeout) {
    const auto started = std::chrono::steady_clock::now();
    const auto until = started + kSecureBringUp;
    bool told = false;
    const auto progress = [&](const std::string& what) {
        if (!told) {
            std::cerr << "tritonz: " << verb << ": " << what << "...\n";
            told = true;
        }
    };
    for (;;) {
        Participant p(ctx.dds);
        PilotClient pilot(p, msg::PILOT_SOURCE_TOPSIDE, "tritonz-cli");
        const auto left = std::chrono::duration_cast<Duration>(until - std::chrono::steady_clock::now());
        const bool last = left <= kSecureAttempt + kSecureAttempt / 2;
        const RequestWait wait{timeout, last ? left : Duration(kSecureAttempt), progress, started};
        auto r = pilot.request(req, wait, [&] { return cancelled(ctx); });
        const bool stuck = r.outcome == RequestResult::Outcome::NoPropulsion && still_bringing_up(heard_propulsion(p));
        if (!stuck || last || cancelled(ctx)) {
            return r;
        }
        spdlog::debug("no match with tritonz-propulsion after {:.1f} s: a fresh participant tries",
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    }
}
}  // namespace

CLI::App* add_request_verb(CLI::App& app, Context& ctx, const std::string& name, const std::string& description,
                           std::function<PilotRequest()> request) {
    auto timeout_s = std::make_shared<double>(3.0);
    auto* cmd = app.add_subcommand(name, description);
    cmd->add_option("--timeout", *timeout_s,
                    "seconds to wait for propulsion's answer (with DDS Security on, counted once the vehicle is reached)")
        ->check(checks::in_range(0.1, 600.0))
        ->capture_default_str();
    cmd->callback([&ctx, timeout_s, name, request] {
        PilotRequest req = request();
        req.id = new_request_id();
        const auto r = ctx.dds.keys_dir.empty() ? hedged_request(ctx, req, from_seconds(*timeout_s))
                                                : secure_request(ctx, name, req, from_seconds(*timeout_s));
        if (!r.ok()) {
            fail(ctx, name + ": " + r.message);
            return;
        }
        std::cout << r.message << "\n";
    });
    return cmd;
}

}  // namespace tritonz::cli
