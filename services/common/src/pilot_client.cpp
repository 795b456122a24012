#include "tritonz/runtime/pilot_client.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <random>
#include <thread>

#include "tritonz/runtime/message_fields.hpp"

namespace tritonz {

std::uint32_t ownership_strength(msg::PilotSource source) {
    switch (source) {
        case msg::PILOT_SOURCE_TOPSIDE: return 40;
        case msg::PILOT_SOURCE_WEB: return 30;
        case msg::PILOT_SOURCE_AUTOPILOT: return 20;
        case msg::PILOT_SOURCE_HANDHELD: return 10;
        case msg::PILOT_SOURCE_NONE:
        case msg::PILOT_SOURCE_TEST: break;
    }
    return 5;
}

std::string source_name(msg::PilotSource source) { return msg::enum_short_name(source); }

std::string describe_in_control(msg::PilotSource source, const std::string& by, std::uint32_t strength) {
    const bool named = source != msg::PILOT_SOURCE_NONE;
    if (!named && strength == 0 && by.empty()) {
        return "NONE";
    }
    std::string out = named ? source_name(source) : "a writer";  // its samples name no source
    if (!by.empty()) {
        out += " '" + by + "'";
    }
    if (strength > 0) {
        out += " (strength " + std::to_string(strength) + ")";
    }
    return out;
}

std::string describe_in_control(const msg::PropulsionStatus& s) {
    return describe_in_control(s.active_source(), s.in_control_by().to_string(), s.in_control_strength());
}

std::optional<std::string> outranked_by(const msg::PropulsionStatus& s, std::uint32_t strength) {
    if (s.in_control_strength() <= strength) {
        return std::nullopt;
    }
    return describe_in_control(s) + " is in control";
}

// ---- PropulsionView ----

PropulsionView::PropulsionView(Participant& p) {
    status_reader_ = p.make_reader(topics::propulsion_status, [this](const msg::PropulsionStatus& s, const SampleMeta& meta) {
        {
            std::lock_guard lock(mutex_);
            status_ = s;
            status_at_ = std::chrono::steady_clock::now();
            by_writer_[meta.writer] = {s, status_at_};
        }
        cv_.notify_all();
    });
    outputs_reader_ = p.make_reader(topics::propulsion_thrusters, [this](const msg::ThrusterOutputs& o) {
        std::lock_guard lock(mutex_);
        outputs_ = o;
        outputs_at_ = std::chrono::steady_clock::now();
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

std::optional<Duration> PropulsionView::status_age() const {
    std::lock_guard lock(mutex_);
    if (!status_) {
        return std::nullopt;
    }
    return std::chrono::duration_cast<Duration>(std::chrono::steady_clock::now() - status_at_);
}

std::optional<Duration> PropulsionView::outputs_age() const {
    std::lock_guard lock(mutex_);
    if (!outputs_) {
        return std::nullopt;
    }
    return std::chrono::duration_cast<Duration>(std::chrono::steady_clock::now() - outputs_at_);
}

namespace {
// Status comes at 10 Hz: a writer silent for five periods is gone (or frozen), not a voter.
constexpr auto kLiveStatus = std::chrono::milliseconds(500);
}  // namespace

std::vector<msg::PropulsionStatus> PropulsionView::live_statuses() const {
    std::lock_guard lock(mutex_);
    std::vector<msg::PropulsionStatus> out;
    const auto now = std::chrono::steady_clock::now();
    for (const auto& [writer, entry] : by_writer_) {
        if (now - entry.second < kLiveStatus) {
            out.push_back(entry.first);
        }
    }
    return out;
}

bool PropulsionView::wait_every_status(const std::function<bool(const msg::PropulsionStatus&)>& pred, int writers,
                                       Duration timeout, const std::function<bool()>& stop) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock lock(mutex_);
    for (;;) {
        const auto now = std::chrono::steady_clock::now();
        int live = 0;
        bool all = true;
        for (const auto& [writer, entry] : by_writer_) {
            if (now - entry.second < kLiveStatus) {
                ++live;
                all = all && pred(entry.first);
            }
        }
        if (live >= writers && all) {
            return true;
        }
        if (stop() || now >= deadline) {
            return false;
        }
        cv_.wait_until(lock, std::min(deadline, now + std::chrono::milliseconds(50)));
    }
}

// ---- PilotClient ----

namespace {
WriterOptions with_strength(std::uint32_t strength) {
    WriterOptions o;
    o.ownership_strength = strength;
    return o;
}
}  // namespace

PilotClient::PilotClient(Participant& p, msg::PilotSource source, std::string requester,
                         std::optional<std::uint32_t> strength)
    : participant_(p),
      source_(source),
      requester_(std::move(requester)),
      strength_(strength.value_or(ownership_strength(source))),
      command_writer_(p.make_writer(topics::pilot_command, with_strength(strength_))),
      arm_writer_(p.make_writer(topics::propulsion_arm)),
      view_(p) {}

bool PilotClient::send(msg::PilotCommand command) {
    command.source(source_);
    return command_writer_.publish(command);
}

bool PilotClient::send_neutral(float gain) {
    msg::PilotCommand c;
    c.gain(gain);
    return send(c);
}

std::uint32_t new_request_id() {
    static thread_local std::mt19937 rng{std::random_device{}()};
    return static_cast<std::uint32_t>(rng() | 1u);
}

namespace {
std::function<bool()> stop_on(const ShutdownSignal* shutdown) {
    return [shutdown] { return shutdown != nullptr && shutdown->requested(); };
}
}  // namespace

RequestResult PilotClient::arm(Duration timeout, const ShutdownSignal* shutdown) {
    return request({msg::ARM_ACTION_ARM}, timeout, stop_on(shutdown));
}

RequestResult PilotClient::disarm(Duration timeout, const ShutdownSignal* shutdown) {
    return request({msg::ARM_ACTION_DISARM}, timeout, stop_on(shutdown));
}

RequestResult PilotClient::set_mode(msg::VehicleMode mode, Duration timeout, const ShutdownSignal* shutdown) {
    return request({msg::ARM_ACTION_SET_MODE, mode}, timeout, stop_on(shutdown));
}

RequestResult PilotClient::request(PilotRequest request, Duration timeout, const std::function<bool()>& stop) {
    RequestWait wait;
    wait.answer = timeout;
    return this->request(request, wait, stop);
}

std::optional<RemoteParticipant> heard_propulsion(const Participant& p) {
    std::optional<RemoteParticipant> best;
    for (auto& r : p.remote_participants("tritonz-propulsion")) {
        if (!best || r.authentication > best->authentication) {
            best = std::move(r);
        }
    }
    return best;
}

bool still_bringing_up(const std::optional<RemoteParticipant>& propulsion) {
    return propulsion && propulsion->authentication != RemoteParticipant::Authentication::Failed;
}

namespace {

// When each step of reaching propulsion was first seen (TRITONZ_LOG_LEVEL=debug): where a fresh
// participant's time goes over a lossy link.
struct ReachTrace {
    explicit ReachTrace(std::chrono::steady_clock::time_point started) : start(started) {}
    std::chrono::steady_clock::time_point start;
    std::optional<double> announced, authenticated, arm_matched, status;

    void note(std::optional<double>& step, bool seen, std::chrono::steady_clock::time_point now) {
        if (seen && !step) {
            step = std::chrono::duration<double>(now - start).count();
        }
    }
    std::string describe() const {
        const auto at = [](const std::optional<double>& t) { return t ? fmt::format("{:.2f} s", *t) : std::string("-"); };
        return fmt::format("announced {}, authenticated {}, propulsion/arm matched {}, its status {}", at(announced),
                           at(authenticated), at(arm_matched), at(status));
    }
};

std::string seconds_text(Duration d) { return fmt::format("{:.1f}", to_seconds(d)); }
}  // namespace

std::string PilotClient::not_reached(Duration waited) const {
    using A = RemoteParticipant::Authentication;
    const auto heard = heard_propulsion(participant_);
    const std::string vehicle = participant_.options().vehicle;
    if (!heard) {
        return "no propulsion service answers on propulsion/arm: tritonz-propulsion is not running or not reachable, or "
               "the vehicle runs DDS Security and this side has no TRITONZ_KEYS";
    }
    const std::string no_answer = "no answer from the vehicle in " + seconds_text(waited) + " s";
    switch (heard->authentication) {
        case A::NotNeeded:
            return no_answer + ": tritonz-propulsion is heard on this link but its propulsion/arm does not match: the "
                               "vehicle runs DDS Security and this side has no TRITONZ_KEYS, or it is not vehicle '" +
                   vehicle + "'";
        case A::Failed:
            return no_answer + ": DDS Security authentication with tritonz-propulsion failed (keys from another CA than "
                               "TRITONZ_KEYS=" + participant_.options().keys_dir + "?)";
        case A::Running:
            return no_answer + "; with DDS Security on, authentication over this link may still be running "
                               "(tritonz-propulsion is heard, its handshake has not finished)";
        case A::Done:
            break;
    }
    return no_answer + "; with DDS Security on, secure discovery over this link may still be running (authenticated "
                       "with tritonz-propulsion, its propulsion/arm or propulsion/status not matched yet), or it is "
                       "not vehicle '" + vehicle + "'";
}

RequestResult PilotClient::request(PilotRequest request, const RequestWait& wait, const std::function<bool()>& stop) {
    using Outcome = RequestResult::Outcome;
    std::lock_guard lock(request_mutex_);
    const auto start = std::chrono::steady_clock::now();
    auto deadline = start + wait.answer;
    // While a secure participant is still coming up it has the longer of the two waits.
    const auto bring_up_until = start + std::max(wait.reach, wait.answer);
    const auto left = [&] {
        return std::max(Duration{0}, std::chrono::duration_cast<Duration>(deadline - std::chrono::steady_clock::now()));
    };
    const bool secure = !participant_.options().keys_dir.empty();
    const bool reach_first = wait.reach > Duration{0};
    ReachTrace trace(start);
    bool told = false;
    for (;;) {
        if (stop()) {
            return {Outcome::Cancelled, "cancelled"};
        }
        const auto now = std::chrono::steady_clock::now();
        const bool matched = arm_writer_.matched_readers() >= 1;
        const auto age = view_.status_age();
        const bool status_live = age && *age < kLiveStatus;
        // Reached: the request can go out, and (reach_first) its answer can come back.
        if (matched && (!reach_first || status_live)) {
            trace.note(trace.arm_matched, true, now);
            trace.note(trace.status, status_live, now);
            break;
        }
        const auto heard = reach_first ? heard_propulsion(participant_) : std::nullopt;
        trace.note(trace.announced, heard.has_value(), now);
        trace.note(trace.authenticated, heard && heard->authentication == RemoteParticipant::Authentication::Done, now);
        trace.note(trace.arm_matched, matched, now);
        trace.note(trace.status, status_live, now);
        const bool bringing_up = secure && still_bringing_up(heard);
        const auto give_up = bringing_up ? bring_up_until : start + wait.answer;
        if (now >= give_up) {
            if (reach_first) {
                spdlog::debug("request not sent: {}", trace.describe());
            }
            return {Outcome::NoPropulsion, not_reached(std::chrono::duration_cast<Duration>(now - wait.since.value_or(start)))};
        }
        if (secure && reach_first && !told && wait.on_progress && now - start > std::chrono::milliseconds(500)) {
            told = true;
            wait.on_progress(heard && heard->authentication == RemoteParticipant::Authentication::Done
                                 ? "authenticated with the vehicle, matching its endpoints"
                                 : "authenticating with the vehicle");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (reach_first) {
        deadline = std::chrono::steady_clock::now() + wait.answer;
        spdlog::debug("reached tritonz-propulsion: {}", trace.describe());
    }
    const std::uint32_t id = request.id != 0 ? request.id : new_request_id();
    msg::ArmRequest req;
    req.action(request.action);
    req.mode(request.mode);
    req.source(source_);
    req.requester(requester_);
    req.request_id(id);
    req.set_depth_target(request.depth_target_m.has_value());
    req.depth_target_m(request.depth_target_m.value_or(0));
    req.set_heading_target(request.heading_target_rad.has_value());
    req.heading_target_rad(request.heading_target_rad.value_or(0));
    // Every matched propulsion gets it (reliable) and must answer: a second one on the vehicle
    // is a fault that no request may paper over. A reader of propulsion/arm is not always a
    // propulsion (tritonz record, tritonz-recorder, topic echo read it too): the ones that also
    // report a live status are.
    const int propulsions =
        std::max(1, std::min(arm_writer_.matched_readers(), static_cast<int>(view_.live_statuses().size())));
    arm_writer_.publish(req);
    // Our answer, from propulsion's recent answers: another requester's request may follow ours
    // before our status reader sees the one that answered it.
    std::optional<msg::RequestAnswer> answer;
    const auto answered = [&](const msg::PropulsionStatus& s) {
        for (const auto& a : s.recent_answers()) {
            if (a.request_id() == id) {
                answer = a;
                return true;
            }
        }
        return false;
    };
    // Under DDS Security propulsion's reader may not have matched our writer yet when ours
    // matched its reader (its side needs our writer's crypto tokens, a lost one repaired by a 3 s
    // heartbeat): until propulsion acknowledges the request, a fresh participant is still coming
    // up, and the answer's timeout counts from the acknowledgment.
    bool acknowledged = !(secure && reach_first);
    for (;;) {
        const auto slice = acknowledged ? left() : std::min(left(), Duration{std::chrono::milliseconds(100)});
        if (view_.wait_every_status(answered, propulsions, std::max(slice, Duration{std::chrono::milliseconds(1)}), stop)) {
            break;
        }
        if (stop()) {
            return {Outcome::Cancelled, "cancelled"};
        }
        const auto now = std::chrono::steady_clock::now();
        if (!acknowledged && arm_writer_.wait_acknowledged(Duration{0})) {
            acknowledged = true;
            deadline = std::max(deadline, now + wait.answer);
            continue;
        }
        if (now < deadline || (!acknowledged && now < bring_up_until)) {
            continue;
        }
        if (!acknowledged) {
            return {Outcome::NoPropulsion, "the request did not reach propulsion in " +
                                           seconds_text(std::chrono::duration_cast<Duration>(now - wait.since.value_or(start))) +
                                           " s: with DDS Security on, secure discovery over this link may still be running "
                                           "(propulsion/arm matched, the request not acknowledged)"};
        }
        return {Outcome::NoAnswer, propulsions > 1 ? "not every one of the " + std::to_string(propulsions) +
                                                         " propulsion services on this vehicle answered within the timeout"
                                                   : "propulsion did not answer the request within the timeout"};
    }
    const auto all = view_.live_statuses();
    if (all.size() > 1) {
        int armed = 0;
        for (const auto& st : all) {
            armed += st.armed() ? 1 : 0;
        }
        return {Outcome::Conflict, std::to_string(all.size()) + " propulsion services answer for this vehicle (" +
                                       std::to_string(armed) + " armed); there must be one: stop the extra one"};
    }
    if (reach_first) {
        spdlog::debug("request {:#x} answered {:.2f} s after the start", id,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    const bool done = answer->accepted();  // set: every live status answered
    if (done) {
        std::string what = request.action == msg::ARM_ACTION_ARM      ? "armed"
                           : request.action == msg::ARM_ACTION_DISARM ? "disarmed"
                                                                      : "mode " + msg::enum_short_name(request.mode);
        return {Outcome::Accepted, what};
    }
    const std::string reason = answer->refusal().to_string();
    return {Outcome::Refused, "refused: " + (reason.empty() ? std::string("propulsion gave no reason") : reason)};
}

// ---- GripperClient ----

GripperClient::GripperClient(Participant& p, msg::PilotSource source, std::optional<std::uint32_t> strength)
    : source_(source),
      writer_(p.make_writer(topics::manipulation_command, with_strength(strength.value_or(ownership_strength(source))))) {}

bool GripperClient::send(msg::GripperAction action, float position, float speed) {
    command_.action(action);
    command_.position(position);
    command_.speed(speed);
    command_.source(source_);
    return writer_.publish(command_);
}

}  // namespace tritonz
