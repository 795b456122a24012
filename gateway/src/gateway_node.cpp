#include "gateway_node.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <numbers>

#include "tritonz/runtime/message_fields.hpp"

namespace tritonz::gateway {

namespace {
constexpr auto kLcdPeriod = std::chrono::milliseconds(500);
constexpr auto kLinkPeriod = std::chrono::seconds(1);
constexpr auto kRequestTimeout = std::chrono::seconds(2);
// How long the LCD shows why the vehicle refused the handheld's request: read at a glance, then
// back to the live lines.
constexpr auto kNoticeShown = std::chrono::seconds(4);
// A sample older than a few of its periods is not the present state.
constexpr auto kSensingStale = std::chrono::seconds(5);
constexpr auto kPropulsionStale = std::chrono::seconds(1);
constexpr auto kNavigationStale = std::chrono::seconds(1);  // depth at 25 Hz, attitude at 50 Hz
constexpr auto kGainShown = std::chrono::seconds(3);        // the gain's page after a step

std::string short_failsafe(msg::FailsafeReason r) {
    switch (r) {
        case msg::FAILSAFE_NONE: return "";
        case msg::FAILSAFE_PILOT_LOSS: return "LINK";
        case msg::FAILSAFE_LEAK: return "LEAK";
        case msg::FAILSAFE_LOW_BATTERY: return "BATT";
        case msg::FAILSAFE_CRITICAL_BATTERY: return "BAT!";
        case msg::FAILSAFE_OVER_TEMPERATURE: return "TEMP";
        case msg::FAILSAFE_OUTPUT_FAULT: return "OUT";
        case msg::FAILSAFE_DUPLICATE_SERVICE: return "DUP";
        case msg::FAILSAFE_SENSING_LOST: return "SENS";
        case msg::FAILSAFE_CONTROL_STALL: return "CTRL";
        case msg::FAILSAFE_PROPULSION_RESTART: return "RST";
    }
    return "?";
}

std::string short_pilot(msg::PilotSource s) {
    switch (s) {
        case msg::PILOT_SOURCE_HANDHELD: return "HND";
        case msg::PILOT_SOURCE_TOPSIDE: return "TOP";
        case msg::PILOT_SOURCE_WEB: return "WEB";
        case msg::PILOT_SOURCE_AUTOPILOT: return "AUT";
        case msg::PILOT_SOURCE_TEST: return "TST";
        case msg::PILOT_SOURCE_NONE: break;
    }
    return "---";
}

template <class T>
std::optional<T> fresh(const Latest<T>& latest, Duration stale) {
    const auto age = latest.age();
    return age && *age < stale ? latest.value() : std::nullopt;
}
}  // namespace

GatewayConfig load_gateway_config(const ConfigSection& root) {
    GatewayConfig c;
    const auto radio = root.section("radio");
    c.device = radio.text("device", c.device);
    c.baud = static_cast<int>(radio.integer("baud", c.baud, 9600, 921600));
    c.silence_timeout = from_seconds(radio.number("silence_timeout_s", to_seconds(c.silence_timeout), 0.05, 2.0));
    c.quality_window = from_seconds(radio.number("quality_window_s", to_seconds(c.quality_window), 1.0, 60.0));
    c.strength = static_cast<std::uint32_t>(root.integer("ownership_strength", ownership_strength(msg::PILOT_SOURCE_HANDHELD), 1, 1000));
    c.mapping = load_mapping(root);
    return c;
}

GatewayNode::GatewayNode(Participant& participant, const GatewayConfig& config, Clock& clock)
    : config_(config),
      clock_(clock),
      receiver_(config.mapping, config.quality_window, config.silence_timeout),
      port_(config.device, config.baud),
      health_(participant, "gateway"),
      pilot_(participant, msg::PILOT_SOURCE_HANDHELD, "tritonz-gateway", config.strength),
      gripper_(participant, msg::PILOT_SOURCE_HANDHELD, config.strength),
      link_writer_(participant.make_writer(topics::gateway_link)),
      environment_(participant, topics::sensing_environment),
      battery_(participant, topics::sensing_battery),
      leak_(participant, topics::sensing_leak),
      depth_(participant, topics::sensing_depth),
      attitude_(participant, topics::sensing_attitude) {
    health_.yield_to_older(participant, "two gateways would read one radio and send its commands twice");
}

GatewayNode::~GatewayNode() {
    if (pending_request_.valid()) {
        pending_request_.wait();
    }
}

void GatewayNode::on_port_event(hardware::FramedPort::Event event, const std::string& detail) {
    if (event == hardware::FramedPort::Event::Opened) {
        spdlog::info("radio bridge on {}: listening for the handheld", detail);
        health_.set(msg::HEALTH_OK, "radio on " + detail);
    } else {
        spdlog::warn("radio bridge unavailable: {}; retrying every 0.5 s, no handheld commands until it is back", detail);
        health_.set(msg::HEALTH_DEGRADED, "radio unavailable: " + detail);
    }
    // Either way the next frame starts afresh (LinkQuality decides, the mapping follows).
    receiver_.on_reopen();
}

void GatewayNode::request(PilotRequest request, const std::string& what) {
    if (pending_request_.valid() && pending_request_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
        spdlog::info("handheld {} ignored: the previous request is still waiting for propulsion", what);
        return;
    }
    // Not on the radio loop: an answer takes up to the timeout, and button frames keep coming.
    pending_request_ = std::async(std::launch::async, [this, request, what] {
        const auto r = pilot_.request(request, kRequestTimeout, [] { return false; });
        spdlog::info("handheld {}: {}", what, r.message);
        std::string notice;
        using O = RequestResult::Outcome;
        if (r.outcome == O::Refused) {
            // The reason alone: 32 columns have no room for the "refused: " the pilot can infer.
            notice = r.message.rfind("refused: ", 0) == 0 ? r.message.substr(9) : r.message;
        } else if (r.outcome == O::NoPropulsion || r.outcome == O::NoAnswer) {
            notice = what + ": no answer from propulsion";
        } else if (r.outcome == O::Conflict) {
            notice = "two propulsion services answer";
        }
        std::lock_guard lock(notice_mutex_);
        notice_ = notice;
        notice_until_ = clock_.now() + kNoticeShown;
    });
}

void GatewayNode::on_frame(const serial::Frame& frame) {
    const TimePoint now = clock_.now();
    if (frame.type == static_cast<std::uint8_t>(serial::MessageType::Heartbeat)) {
        return;  // the bridge is alive; the handheld's own packets are what count for the link
    }
    const auto buttons = serial::parse_as<serial::ButtonsMsg>(frame);
    if (!buttons) {
        if (++unknown_types_ == 1 || unknown_types_ % 100 == 0) {
            spdlog::warn("radio frame of type {:#04x} with {} payload bytes is not a button frame ({} so far): ignored",
                         frame.type, frame.payload.size(), unknown_types_);
        }
        return;
    }
    const auto received = receiver_.on_buttons(now, frame.seq, *buttons);
    if (!received) {
        return;  // a duplicate or a replay: acting on it would repeat an old command
    }
    const auto fresh = received->fresh_start;
    // A silence too: a button already down in the frame after it is not a press (held across the
    // outage, as far as the gateway can tell), so a press the pilot made then is dropped, and the
    // log says why.
    if ((fresh == FreshStart::HandheldRebooted || fresh == FreshStart::SequenceRestarted ||
         fresh == FreshStart::AfterSilence) &&
        (!reboot_logged_ || now - *reboot_logged_ > std::chrono::seconds(1))) {
        spdlog::info("handheld: {} (seq {}, boot id {}): its buttons start afresh, gain {:.1f}", describe(fresh), frame.seq,
                     buttons->boot_id, receiver_.gain());
        reboot_logged_ = now;
    }
    const HandheldIntent& in = received->intent;
    msg::PilotCommand c;
    c.surge(in.surge);
    c.sway(in.sway);
    c.heave(in.heave);
    c.yaw(in.yaw);
    c.gain(in.gain);
    pilot_.send(c);
    switch (in.gripper) {
        case GripperDrive::Open: gripper_.send(msg::GRIPPER_ACTION_OPEN); break;
        case GripperDrive::Close: gripper_.send(msg::GRIPPER_ACTION_CLOSE); break;
        case GripperDrive::Stop: gripper_.send(msg::GRIPPER_ACTION_STOP); break;
        case GripperDrive::None: break;
    }
    if (in.gain_changed) {
        spdlog::info("handheld gain {:.1f}", in.gain);
        gain_shown_until_ = now + kGainShown;
    }
    if (in.disarm || in.arm) {
        request({in.arm ? msg::ARM_ACTION_ARM : msg::ARM_ACTION_DISARM}, in.arm ? "arm" : "disarm");
    } else if (in.toggle_depth_hold || in.toggle_heading_hold) {
        const auto status = pilot_.propulsion().status();
        const auto mode = status ? status->mode() : msg::VEHICLE_MODE_MANUAL;
        const HoldMode current = mode == msg::VEHICLE_MODE_DEPTH_HOLD     ? HoldMode::DepthHold
                             : mode == msg::VEHICLE_MODE_HEADING_HOLD ? HoldMode::HeadingHold
                             : mode == msg::VEHICLE_MODE_STABILIZE    ? HoldMode::Stabilize
                                                                      : HoldMode::Manual;
        const HoldMode next = toggled(current, in.toggle_depth_hold, in.toggle_heading_hold);
        const auto wanted = next == HoldMode::DepthHold     ? msg::VEHICLE_MODE_DEPTH_HOLD
                            : next == HoldMode::HeadingHold ? msg::VEHICLE_MODE_HEADING_HOLD
                            : next == HoldMode::Stabilize   ? msg::VEHICLE_MODE_STABILIZE
                                                            : msg::VEHICLE_MODE_MANUAL;
        request({msg::ARM_ACTION_SET_MODE, wanted}, "mode " + msg::enum_short_name(wanted));
    }
}

void GatewayNode::send_lcd() {
    LcdInputs in;
    if (const auto e = fresh(environment_, kSensingStale); e && e->valid()) {
        in.temperature_c = e->temperature_c();
        in.humidity_pct = e->humidity_pct();
    }
    if (const auto b = fresh(battery_, kSensingStale); b && b->valid()) {
        in.battery_pct = b->remaining_pct();
    }
    if (const auto l = fresh(leak_, kSensingStale)) {
        in.leak = l->detected();
    }
    const auto status = pilot_.propulsion().status();
    const auto age = pilot_.propulsion().status_age();
    in.propulsion_heard = status && age && *age < kPropulsionStale;
    if (in.propulsion_heard) {
        in.armed = status->armed();
        in.failsafe = status->failsafe_active() ? short_failsafe(status->failsafe_reason()) : "";
        in.restarted = status->last_event().stamp_ns() != 0 && status->last_event().reason() == msg::FAILSAFE_PROPULSION_RESTART;
        in.pilot = short_pilot(status->active_source());
        in.handheld_in_control = status->active_source() == msg::PILOT_SOURCE_HANDHELD;
    } else {
        in.pilot = "---";
    }
    if (in.propulsion_heard) {
        switch (status->mode()) {
            case msg::VEHICLE_MODE_DEPTH_HOLD: in.hold = "DH"; break;
            case msg::VEHICLE_MODE_HEADING_HOLD: in.hold = "HH"; break;
            case msg::VEHICLE_MODE_STABILIZE: in.hold = "ST"; break;
            default: break;
        }
    }
    if (const auto d = fresh(depth_, kNavigationStale); d && d->valid()) {
        in.depth_m = d->depth_m();
    }
    if (const auto a = fresh(attitude_, kNavigationStale); a && a->valid()) {
        in.heading_deg = static_cast<int>(std::lround(a->heading_rad() * 180 / std::numbers::pi)) % 360;
    }
    // Pages take turns every 2 s (4 frames at 2 Hz) where the vehicle has the sensors at all.
    const bool has_navigation = depth_.value() || attitude_.value();
    in.navigation_page = has_navigation && (lcd_frames_++ / 4) % 2 == 1 && clock_.now() >= gain_shown_until_;
    in.link_quality_pct = receiver_.quality().snapshot(clock_.now()).quality_pct();
    in.gain = receiver_.gain();
    {
        std::lock_guard lock(notice_mutex_);
        if (clock_.now() < notice_until_) {
            in.notice = notice_;
        }
    }
    const auto lcd = lay_out_lcd(in);
    port_.send(static_cast<std::uint8_t>(serial::MessageType::LcdText), lcd.payload());
}

void GatewayNode::publish_link() {
    const auto s = receiver_.quality().snapshot(clock_.now());
    if (s.connected != was_connected_) {
        if (s.connected) {
            spdlog::info("handheld heard (rssi {} dBm)", s.rssi_dbm.value_or(0));
        } else if (s.frames_received > 0) {
            spdlog::warn("handheld silent for {:.1f} s: no commands from it; propulsion's failsafe acts",
                         s.last_frame_age ? to_seconds(*s.last_frame_age) : 0.0);
        }
        was_connected_ = s.connected;
    }
    msg::LinkStatus m;
    m.link("espnow");
    m.connected(s.connected);
    m.loss_pct(static_cast<float>(s.loss_pct));
    m.rtt_ms(-1.0f);  // one-way link: the handheld does not echo, so no round trip to measure
    m.rssi_dbm(static_cast<std::int16_t>(s.rssi_dbm.value_or(0)));
    const auto count = [](std::uint64_t n) { return static_cast<std::uint32_t>(n); };
    const auto& port = port_.stats();
    m.crc_errors(count(port.crc_errors));
    m.cobs_errors(count(port.cobs_errors));
    m.short_frames(count(port.too_short));
    m.oversized_frames(count(port.oversized));
    m.version_errors(count(port.bad_version));
    m.unknown_types(count(unknown_types_));
    m.frames_received(count(s.frames_received));
    m.frames_lost(count(s.frames_lost));
    m.old_frames(count(s.old_frames));
    m.handheld_reboots(count(s.reboots));
    m.last_frame_age_ms(s.last_frame_age ? static_cast<float>(to_seconds(*s.last_frame_age) * 1000.0) : -1.0f);
    link_writer_.publish(m);
}

void GatewayNode::run(const ShutdownSignal& shutdown, Heartbeat& heartbeat) {
    spdlog::info("gateway: radio {} at {} baud, ownership strength {} (topside {}), silent after {:.2f} s",
                 config_.device, config_.baud, pilot_.strength(), ownership_strength(msg::PILOT_SOURCE_TOPSIDE),
                 to_seconds(config_.silence_timeout));
    TimePoint next_lcd = clock_.now();
    TimePoint next_link = clock_.now();
    const auto handle_frame = [this](const serial::Frame& f) { on_frame(f); };
    const auto on_event = [this](hardware::FramedPort::Event e, const std::string& d) { on_port_event(e, d); };
    while (!shutdown.requested() && !health_.yield_reason()) {
        heartbeat.beat();
        port_.poll(std::chrono::milliseconds(20), handle_frame, on_event);
        const TimePoint now = clock_.now();
        if (now >= next_lcd) {
            send_lcd();
            next_lcd = now + kLcdPeriod;
        }
        // At once when the handheld is lost or found: the pilot must not learn of a lost link a
        // second late.
        if (receiver_.quality().connected(now) != was_connected_) {
            publish_link();
        }
        if (now >= next_link) {
            publish_link();
            // At most a line a second, whatever is thrown at the port.
            const auto& st = port_.stats();
            if (st.rejected() > rejected_logged_) {
                spdlog::warn("radio: {} frames dropped in the last second ({} crc, {} cobs, {} short, {} oversized, {} version so far)",
                             st.rejected() - rejected_logged_, st.crc_errors, st.cobs_errors, st.too_short, st.oversized,
                             st.bad_version);
                rejected_logged_ = st.rejected();
            }
            if (const auto old = receiver_.quality().snapshot(now).old_frames; old > old_logged_) {
                spdlog::warn("radio: {} duplicated, replayed or late frames ignored in the last second ({} so far)",
                             old - old_logged_, old);
                old_logged_ = old;
            }
            next_link = now + kLinkPeriod;
        }
    }
    spdlog::info("stopping; no more handheld commands (propulsion's failsafe takes over if nobody else drives)");
    if (const auto reason = health_.yield_reason()) {
        throw std::runtime_error(*reason);
    }
}

}  // namespace tritonz::gateway
