#pragma once
// The data-space contract (DESIGN.md section 2): every topic name, its type and its QoS class.
// Services and tools name topics only through these constants.

#include <string_view>

#include <tritonz/msg/healthPubSubTypes.h>
#include <tritonz/msg/linkPubSubTypes.h>
#include <tritonz/msg/manipulationPubSubTypes.h>
#include <tritonz/msg/pilotPubSubTypes.h>
#include <tritonz/msg/propulsionPubSubTypes.h>
#include <tritonz/msg/sensingPubSubTypes.h>
#include <tritonz/msg/vehiclePubSubTypes.h>
#include <tritonz/msg/videoPubSubTypes.h>

namespace tritonz {

// Each class is a pair of profiles "<class>_writer" / "<class>_reader" in the XML file.
enum class QosClass { Command, Request, State, Telemetry, Video, Health };

std::string_view profile_stem(QosClass c);

template <class T, class TypeSupportT>
struct TopicSpec {
    using Type = T;
    using Support = TypeSupportT;
    std::string_view name;
    QosClass qos;
};

namespace topics {
using namespace tritonz::msg;
inline constexpr TopicSpec<PilotCommand, PilotCommandPubSubType> pilot_command{"pilot/command", QosClass::Command};
inline constexpr TopicSpec<ArmRequest, ArmRequestPubSubType> propulsion_arm{"propulsion/arm", QosClass::Request};
inline constexpr TopicSpec<ThrusterOutputs, ThrusterOutputsPubSubType> propulsion_thrusters{"propulsion/thrusters", QosClass::Telemetry};
inline constexpr TopicSpec<PropulsionStatus, PropulsionStatusPubSubType> propulsion_status{"propulsion/status", QosClass::State};
inline constexpr TopicSpec<GripperCommand, GripperCommandPubSubType> manipulation_command{"manipulation/command", QosClass::Command};
inline constexpr TopicSpec<GripperState, GripperStatePubSubType> manipulation_state{"manipulation/state", QosClass::Telemetry};
inline constexpr TopicSpec<Environment, EnvironmentPubSubType> sensing_environment{"sensing/environment", QosClass::Telemetry};
inline constexpr TopicSpec<Battery, BatteryPubSubType> sensing_battery{"sensing/battery", QosClass::Telemetry};
inline constexpr TopicSpec<Leak, LeakPubSubType> sensing_leak{"sensing/leak", QosClass::State};
inline constexpr TopicSpec<VideoFrame, VideoFramePubSubType> video_frame{"video/frame", QosClass::Video};
inline constexpr TopicSpec<Detections, DetectionsPubSubType> video_detections{"video/detections", QosClass::Telemetry};
inline constexpr TopicSpec<LinkStatus, LinkStatusPubSubType> gateway_link{"gateway/link", QosClass::Telemetry};
inline constexpr TopicSpec<Health, HealthPubSubType> system_health{"system/health", QosClass::Health};
inline constexpr TopicSpec<VehicleState, VehicleStatePubSubType> sim_ground_truth{"sim/ground_truth", QosClass::Telemetry};
inline constexpr TopicSpec<SimControl, SimControlPubSubType> sim_control{"sim/control", QosClass::Request};

// Expands X(spec) for every topic above, for code that must handle all of them (CLI, tests).
#define TRITONZ_FOR_EACH_TOPIC(X)                                                                            \
    X(::tritonz::topics::pilot_command) X(::tritonz::topics::propulsion_arm)                                 \
    X(::tritonz::topics::propulsion_thrusters) X(::tritonz::topics::propulsion_status)                       \
    X(::tritonz::topics::manipulation_command) X(::tritonz::topics::manipulation_state)                      \
    X(::tritonz::topics::sensing_environment) X(::tritonz::topics::sensing_battery)                          \
    X(::tritonz::topics::sensing_leak) X(::tritonz::topics::video_frame)                                     \
    X(::tritonz::topics::video_detections) X(::tritonz::topics::gateway_link)                                \
    X(::tritonz::topics::system_health) X(::tritonz::topics::sim_ground_truth)                               \
    X(::tritonz::topics::sim_control)
}  // namespace topics

}  // namespace tritonz
