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

// Who writes a topic: vehicle services only (outputs, status, telemetry: a sample from anyone
// else would drive or fool the vehicle around its services), or pilot tools (commands, requests).
enum class Writers { Vehicle, Pilot };

template <class T, class TypeSupportT>
struct TopicSpec {
    using Type = T;
    using Support = TypeSupportT;
    std::string_view name;
    QosClass qos;
    Writers writers;
};

// The one list of topics: X(constant, "name", IDL type, QoS class, writers). Everything else (the
// constants below, the CLI's registry, the tests over every topic) is derived from it.
#define TRITONZ_TOPIC_LIST(X)                                                               \
    X(pilot_command, "pilot/command", PilotCommand, Command, Pilot)                         \
    X(propulsion_arm, "propulsion/arm", ArmRequest, Request, Pilot)                         \
    X(propulsion_thrusters, "propulsion/thrusters", ThrusterOutputs, Telemetry, Vehicle)    \
    X(propulsion_status, "propulsion/status", PropulsionStatus, State, Vehicle)             \
    X(manipulation_command, "manipulation/command", GripperCommand, Command, Pilot)         \
    X(manipulation_state, "manipulation/state", GripperState, Telemetry, Vehicle)           \
    X(sensing_environment, "sensing/environment", Environment, Telemetry, Vehicle)          \
    X(sensing_battery, "sensing/battery", Battery, Telemetry, Vehicle)                      \
    X(sensing_leak, "sensing/leak", Leak, State, Vehicle)                                   \
    X(sensing_depth, "sensing/depth", Depth, Telemetry, Vehicle)                            \
    X(sensing_attitude, "sensing/attitude", Attitude, Telemetry, Vehicle)                   \
    X(video_frame, "video/frame", VideoFrame, Video, Vehicle)                               \
    X(video_detections, "video/detections", Detections, Telemetry, Vehicle)                 \
    X(video_feedback, "video/feedback", VideoFeedback, Telemetry, Pilot)                    \
    X(video_setting, "video/setting", VideoSetting, State, Vehicle)                         \
    X(gateway_link, "gateway/link", LinkStatus, Telemetry, Vehicle)                         \
    X(system_health, "system/health", Health, Health, Vehicle)                              \
    X(sim_ground_truth, "sim/ground_truth", VehicleState, Telemetry, Vehicle)               \
    X(sim_control, "sim/control", SimControl, Request, Pilot)                               \
    X(sim_sensors, "sim/sensors", SimSensors, Telemetry, Vehicle)                           \
    X(sim_navigation, "sim/navigation", SimNavigation, Telemetry, Vehicle)

namespace topics {
#define TRITONZ_DECLARE_TOPIC(id, topic_name, type, qos, writers) \
    inline constexpr TopicSpec<::tritonz::msg::type, ::tritonz::msg::type##PubSubType> id{topic_name, QosClass::qos, Writers::writers};
TRITONZ_TOPIC_LIST(TRITONZ_DECLARE_TOPIC)
#undef TRITONZ_DECLARE_TOPIC
}  // namespace topics

}  // namespace tritonz
