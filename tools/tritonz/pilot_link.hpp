#pragma once
// What the pilot verbs (arm, disarm, teleop, status, trial) share: arm requests answered
// through propulsion/status, and the latest status and outputs as they arrive.

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "context.hpp"

namespace tritonz::cli {

// Default ownership strengths on pilot/command: the topside outranks the web page, which
// outranks the handheld; scripted trials sit between web and handheld.
std::uint32_t default_strength(msg::PilotSource source);

class PropulsionView {
public:
    explicit PropulsionView(Participant& p);
    std::optional<msg::PropulsionStatus> status() const;
    std::optional<msg::ThrusterOutputs> outputs() const;
    // Waits until a status satisfies `pred`; false on timeout or shutdown.
    bool wait_status(const std::function<bool(const msg::PropulsionStatus&)>& pred, Duration timeout,
                     const ShutdownSignal& shutdown) const;
    int status_writers() const { return status_reader_.matched_writers(); }

private:
    mutable std::mutex mutex_;
    mutable std::condition_variable cv_;
    std::optional<msg::PropulsionStatus> status_;
    std::optional<msg::ThrusterOutputs> outputs_;
    Reader<msg::PropulsionStatus> status_reader_;
    Reader<msg::ThrusterOutputs> outputs_reader_;
};

struct ArmResult {
    bool ok = false;
    std::string message;
};

// Sends an arm or disarm request and waits for propulsion/status to answer it.
ArmResult request_arming(Participant& p, PropulsionView& view, msg::ArmAction action, const std::string& requester,
                         Duration timeout, const ShutdownSignal& shutdown);

std::string source_name(msg::PilotSource s);

// Registers `tritonz arm` or `tritonz disarm`: one request, the answer printed, exit 1 on refusal.
void add_arming_verb(CLI::App& app, Context& ctx, const std::string& name, const std::string& description,
                     msg::ArmAction action);

}  // namespace tritonz::cli
