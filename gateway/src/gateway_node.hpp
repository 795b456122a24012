#pragma once
// The radio gateway: the handheld's buttons (through the vehicle's ESP8266 on a USB serial port)
// become pilot/command and manipulation/command at the handheld's ownership strength, below the
// topside; the LCD text goes back at 2 Hz; the link's quality goes out on gateway/link at 1 Hz.
// One command per button frame that arrives: when the radio falls silent the gateway falls
// silent too, so propulsion's own pilot-loss failsafe acts on the real outage.

#include <future>
#include <mutex>

#include "tritonz/common/heartbeat.hpp"
#include "tritonz/common/shutdown.hpp"
#include "tritonz/common/serial_protocol.hpp"
#include "tritonz/gateway/handheld_receiver.hpp"
#include "tritonz/gateway/lcd_layout.hpp"
#include "tritonz/hardware/framed_port.hpp"
#include "tritonz/runtime/health.hpp"
#include "tritonz/runtime/latest.hpp"
#include "tritonz/runtime/participant.hpp"
#include "tritonz/runtime/pilot_client.hpp"

namespace tritonz::gateway {

struct GatewayConfig {
    std::string device = "/dev/ttyUSB0";
    int baud = 115200;
    Duration silence_timeout = std::chrono::milliseconds(300);
    Duration quality_window = std::chrono::seconds(5);
    std::uint32_t strength = 0;  // 0: the handheld's default
    MappingConfig mapping;
};
GatewayConfig load_gateway_config(const ConfigSection& root);

class GatewayNode {
public:
    GatewayNode(Participant& participant, const GatewayConfig& config, Clock& clock);
    ~GatewayNode();
    void run(const ShutdownSignal& shutdown, Heartbeat& heartbeat);

private:
    void on_frame(const serial::Frame& frame);
    void on_port_event(hardware::FramedPort::Event event, const std::string& detail);
    // An arm, disarm or mode request, named `what` in the log and on the LCD.
    void request(PilotRequest request, const std::string& what);
    void send_lcd();
    void publish_link();

    // State first (see service_main.hpp for the node shape). Touched by the radio loop only.
    GatewayConfig config_;
    Clock& clock_;
    HandheldReceiver receiver_;
    hardware::FramedPort port_;
    std::uint64_t rejected_logged_ = 0;
    std::uint64_t old_logged_ = 0;
    std::uint64_t unknown_types_ = 0;
    std::future<void> pending_request_;
    bool was_connected_ = false;
    std::uint64_t lcd_frames_ = 0;  // LcdText frames sent: which page the first line shows
    TimePoint gain_shown_until_{};  // after a gain step, the page with the gain stays
    std::optional<TimePoint> reboot_logged_;
    // The answer to the handheld's last refused request, for the LCD; set by the request thread.
    std::mutex notice_mutex_;
    std::string notice_;
    TimePoint notice_until_{};
    // Writers next.
    HealthReporter health_;
    PilotClient pilot_;
    GripperClient gripper_;
    Writer<msg::LinkStatus> link_writer_;
    // Readers last.
    Latest<msg::Environment> environment_;
    Latest<msg::Battery> battery_;
    Latest<msg::Leak> leak_;
    Latest<msg::Depth> depth_;
    Latest<msg::Attitude> attitude_;
};

}  // namespace tritonz::gateway
