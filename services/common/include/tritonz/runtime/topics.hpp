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

// The one list of topics: X(constant, "name", IDL type, QoS class). Everything else (the
// constants below, the CLI's registry, the tests over every topic) is derived from it.
#define TRITONZ_TOPIC_LIST(X)                                                          \
    X(pilot_command, "pilot/command", PilotCommand, Command)                           \
    X(propulsion_arm, "propulsion/arm", ArmRequest, Request)                           \
    X(propulsion_thrusters, "propulsion/thrusters", ThrusterOutputs, Telemetry)        \
    X(propulsion_status, "propulsion/status", PropulsionStatus, State)                 \
    X(manipulation_command, "manipulation/command", GripperCommand, Command)           \
    X(manipulation_state, "manipulation/state", GripperState, Telemetry)               \
    X(sensing_environment, "sensing/environment", Environment, Telemetry)              \
    X(sensing_battery, "sensing/battery", Battery, Telemetry)                          \
    X(sensing_leak, "sensing/leak", Leak, State)                                       \
    X(video_frame, "video/frame", VideoFrame, Video)                                   \
    X(video_detections, "video/detections", Detections, Telemetry)                     \
    X(gateway_link, "gateway/link", LinkStatus, Telemetry)                             \
    X(system_health, "system/health", Health, Health)                                  \
    X(sim_ground_truth, "sim/ground_truth", VehicleState, Telemetry)                   \
    X(sim_control, "sim/control", SimControl, Request)

namespace topics {
#define TRITONZ_DECLARE_TOPIC(id, topic_name, type, qos) \
    inline constexpr TopicSpec<::tritonz::msg::type, ::tritonz::msg::type##PubSubType> id{topic_name, QosClass::qos};
TRITONZ_TOPIC_LIST(TRITONZ_DECLARE_TOPIC)
#undef TRITONZ_DECLARE_TOPIC
}  // namespace topics



}  // namespace tritonz
