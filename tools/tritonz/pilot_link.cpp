#include "pilot_link.hpp"

#include <iostream>
#include <random>

#include "tritonz/runtime/message_fields.hpp"

namespace tritonz::cli {

std::uint32_t default_strength(msg::PilotSource source) {
    switch (source) {
        case msg::PILOT_SOURCE_TOPSIDE: return 40;
        case msg::PILOT_SOURCE_WEB: return 30;
        case msg::PILOT_SOURCE_AUTOPILOT: return 20;
        case msg::PILOT_SOURCE_HANDHELD: return 10;
        default: return 5;
    }
}

std::string source_name(msg::PilotSource s) { return msg::enum_short_name(s); }

void add_arming_verb(CLI::App& app, Context& ctx, const std::string& name, const std::string& description,
                     msg::ArmAction action) {
    auto timeout_s = std::make_shared<double>(3.0);
    auto* cmd = app.add_subcommand(name, description);
    cmd->add_option("--timeout", *timeout_s, "seconds to wait for propulsion's answer")->capture_default_str();
    cmd->callback([&ctx, timeout_s, name, action] {
        Participant p(ctx.dds);
        PropulsionView view(p);
        const auto r = request_arming(p, view, action, "tritonz-cli", from_seconds(*timeout_s), *ctx.shutdown);
        if (!r.ok) {
            fail(ctx, name + " " + r.message);
            return;
        }
        std::cout << r.message << "\n";
    });
}

PropulsionView::PropulsionView(Participant& p) {
    status_reader_ = p.make_reader(topics::propulsion_status, [this](const msg::PropulsionStatus& s) {
        {
            std::lock_guard lock(mutex_);
            status_ = s;
        }
        cv_.notify_all();
    });
    outputs_reader_ = p.make_reader(topics::propulsion_thrusters, [this](const msg::ThrusterOutputs& o) {
        std::lock_guard lock(mutex_);
        outputs_ = o;
    });
}

std::optional<msg::PropulsionStatus> PropulsionView::status() const {
    std::lock_guard lock(mutex_);
    return status_;
}

std::optional<msg::ThrusterOutputs> PropulsionView::outputs() const {
    std::lock_guard lock(mutex_);
    return outputs_;
}

bool PropulsionView::wait_status(const std::function<bool(const msg::PropulsionStatus&)>& pred, Duration timeout,
                                 const ShutdownSignal& shutdown) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock lock(mutex_);
    while (!(status_ && pred(*status_))) {
        const auto now = std::chrono::steady_clock::now();
        if (shutdown.requested() || now >= deadline) {
            return false;
        }
        cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(50)));
    }
    return true;
}

ArmResult request_arming(Participant& p, PropulsionView& view, msg::ArmAction action, const std::string& requester,
                         Duration timeout, const ShutdownSignal& shutdown) {
    auto writer = p.make_writer(topics::propulsion_arm);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (writer.matched_readers() == 0 && std::chrono::steady_clock::now() < deadline && !shutdown.requested()) {
        shutdown.wait_for(std::chrono::milliseconds(10));
    }
    if (writer.matched_readers() == 0) {
        return {false, "no propulsion service answers on propulsion/arm (is tritonz-propulsion running on vehicle '" +
                           p.options().vehicle + "'?)"};
    }
    msg::ArmRequest req;
    req.action(action);
    req.requester(requester.substr(0, 32));
    std::random_device rd;
    const std::uint32_t id = rd() | 1u;  // never 0, the "no request yet" value
    req.request_id(id);
    writer.publish(req);
    writer.wait_acknowledged(std::chrono::seconds(1));
    const auto left = std::max(Duration{0}, std::chrono::duration_cast<Duration>(deadline - std::chrono::steady_clock::now()));
    if (!view.wait_status([id](const msg::PropulsionStatus& s) { return s.last_request_id() == id; }, left, shutdown)) {
        return {false, "propulsion did not answer the request within the timeout"};
    }
    const auto s = *view.status();
    const bool want_armed = action == msg::ARM_ACTION_ARM;
    if (s.armed() == want_armed) {
        return {true, want_armed ? "armed" : "disarmed"};
    }
    return {false, "refused: " + s.last_refusal().to_string()};
}

}  // namespace tritonz::cli
