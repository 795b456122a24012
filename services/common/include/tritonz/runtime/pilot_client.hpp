#pragma once
// What every pilot source needs (teleop, trial, the web page, the radio gateway, the bench): its
// ownership strength on pilot/command, arm / disarm / mode requests answered through
// propulsion/status with a timeout and the refusal's reason, and a live view of propulsion.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {

// Ownership strengths on pilot/command and manipulation/command: the topside outranks the web
// page, which outranks scripted trials, which outrank the handheld. The strongest live writer
// drives; when it falls silent for the command deadline the next one takes over.
std::uint32_t ownership_strength(msg::PilotSource source);
std::string source_name(msg::PilotSource source);  // "TOPSIDE"
// Who drives, as ownership decided and discovery named it: "TOPSIDE 'tritonz-teleop' (strength
// 40)", "NONE". The source is what that writer's samples claim; the name and strength are DDS's.
std::string describe_in_control(const msg::PropulsionStatus& s);
std::string describe_in_control(msg::PilotSource source, const std::string& by, std::uint32_t strength);
// When a writer stronger than `strength` drives: the line for the pilot it outranks.
std::optional<std::string> outranked_by(const msg::PropulsionStatus& s, std::uint32_t strength);

// The latest propulsion/status and propulsion/thrusters, as they arrive.
class PropulsionView {
public:
    explicit PropulsionView(Participant& p);
    std::optional<msg::PropulsionStatus> status() const;
    std::optional<msg::ThrusterOutputs> outputs() const;
    // How long ago each last arrived (by this host's steady clock); nullopt when never.
    std::optional<Duration> status_age() const;
    std::optional<Duration> outputs_age() const;
    // Waits until at least `writers` propulsion processes are heard from (within the last
    // 0.5 s) and the latest status of every one of them satisfies `pred`.
    bool wait_every_status(const std::function<bool(const msg::PropulsionStatus&)>& pred, int writers, Duration timeout,
                           const std::function<bool()>& stop) const;
    // The latest status of each propulsion heard from within the last 0.5 s.
    std::vector<msg::PropulsionStatus> live_statuses() const;

private:
    mutable std::mutex mutex_;
    mutable std::condition_variable cv_;
    std::optional<msg::PropulsionStatus> status_;
    std::map<EntityId, std::pair<msg::PropulsionStatus, std::chrono::steady_clock::time_point>> by_writer_;
    std::optional<msg::ThrusterOutputs> outputs_;
    std::chrono::steady_clock::time_point status_at_;
    std::chrono::steady_clock::time_point outputs_at_;
    Reader<msg::PropulsionStatus> status_reader_;
    Reader<msg::ThrusterOutputs> outputs_reader_;
};

// The answer to a request, never a bare bool.
struct RequestResult {
    // Conflict: more than one propulsion answers for this vehicle; never reported as success.
    enum class Outcome { Accepted, Refused, NoPropulsion, NoAnswer, Conflict, Cancelled };
    Outcome outcome = Outcome::NoAnswer;
    std::string message;  // "armed", or the refusal's reason, or what went missing
    bool ok() const { return outcome == Outcome::Accepted; }
};

// An arm, disarm or mode request. Its id names it on the wire: propulsion answers a request id it
// has already answered again without applying it twice, so one request may be sent through more
// than one client (a fresh `tritonz arm` tries a second participant when the first is slow).
struct PilotRequest {
    msg::ArmAction action = msg::ARM_ACTION_ARM;
    msg::VehicleMode mode = msg::VEHICLE_MODE_MANUAL;
    std::uint32_t id = 0;  // 0: a new id is drawn
    // With SET_MODE: the holds' targets, instead of the depth and heading of the moment.
    std::optional<double> depth_target_m = std::nullopt;
    std::optional<double> heading_target_rad = std::nullopt;
};
std::uint32_t new_request_id();  // random, never 0 (the "no request yet" value)

// The vehicle's propulsion participant as discovery heard it (its announcement), the one furthest
// in authentication if a restart left two; nullopt when not heard.
std::optional<RemoteParticipant> heard_propulsion(const Participant& p);
// Propulsion heard and its authentication not refused: a secure bring-up still worth waiting for.
bool still_bringing_up(const std::optional<RemoteParticipant>& propulsion);
// With DDS Security on, a fresh participant authenticates and then discovers the vehicle's
// endpoints securely, each step repaired by Fast DDS 2.9's fixed 1 s and 3 s timers on a lossy
// link. Fresh tools wait this long for it while tritonz-propulsion is heard and not refused.
constexpr Duration kSecureBringUp = std::chrono::seconds(20);

// How long a request waits. A fresh participant must reach propulsion first (discovery, and with
// DDS Security on the handshake and secure discovery, which over a lossy link take seconds).
struct RequestWait {
    Duration answer{};
    // 0: reaching propulsion and its answer share `answer`. Otherwise reaching it (its arm reader
    // matched and its status heard) may take this long, but beyond `answer` only while DDS
    // Security is on and tritonz-propulsion is heard with its authentication not failed; `answer`
    // then counts from there.
    Duration reach{};
    // Told once, when reaching takes longer than 0.5 s under DDS Security.
    std::function<void(const std::string&)> on_progress;
    // When the caller started waiting, if before this request (a retry): what a failure reports.
    std::optional<std::chrono::steady_clock::time_point> since;
};

// A source's writer of manipulation/command, at the source's ownership strength: the same
// ownership rules as pilot/command. Commands are press-and-hold: send them at 10-20 Hz for as
// long as the gripper should move.
class GripperClient {
public:
    GripperClient(Participant& p, msg::PilotSource source, std::optional<std::uint32_t> strength = std::nullopt);
    bool send(msg::GripperAction action, float position = 0.0f, float speed = 0.0f);

private:
    msg::PilotSource source_;
    msg::GripperCommand command_;
    Writer<msg::GripperCommand> writer_;
};

class PilotClient {
public:
    // `requester` names this tool in propulsion's log (e.g. "tritonz-teleop"). The strength
    // defaults to the source's.
    PilotClient(Participant& p, msg::PilotSource source, std::string requester,
                std::optional<std::uint32_t> strength = std::nullopt);

    // Publishes a pilot command from this source (header and source filled in).
    bool send(msg::PilotCommand command);
    // A centred command: zero demand at the current gain.
    bool send_neutral(float gain = 1.0f);

    RequestResult arm(Duration timeout, const ShutdownSignal* shutdown = nullptr);
    RequestResult disarm(Duration timeout, const ShutdownSignal* shutdown = nullptr);
    RequestResult set_mode(msg::VehicleMode mode, Duration timeout, const ShutdownSignal* shutdown = nullptr);
    // Any of the three; returns Cancelled as soon as `stop` turns true.
    RequestResult request(PilotRequest request, Duration timeout, const std::function<bool()>& stop);
    RequestResult request(PilotRequest request, const RequestWait& wait, const std::function<bool()>& stop);

    const PropulsionView& propulsion() const { return view_; }
    std::uint32_t strength() const { return strength_; }
    msg::PilotSource source() const { return source_; }

private:
    // Why propulsion was not reached after `waited`, from what discovery heard.
    std::string not_reached(Duration waited) const;

    Participant& participant_;
    msg::PilotSource source_;
    std::string requester_;
    std::uint32_t strength_;
    std::mutex request_mutex_;  // one request at a time per client
    Writer<msg::PilotCommand> command_writer_;
    Writer<msg::ArmRequest> arm_writer_;
    PropulsionView view_;  // its readers last
};

}  // namespace tritonz
