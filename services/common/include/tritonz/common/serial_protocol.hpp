#pragma once
// The messages of the TritonZ serial protocol (gateway/PROTOCOL.md has their bytes, rates and
// timeouts). Each is a fixed-layout little-endian payload: to_frame() builds it, parse() reads
// it back and refuses a payload of the wrong length.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "tritonz/common/serial_frame.hpp"

namespace tritonz::serial {

enum class MessageType : std::uint8_t {
    Buttons = 0x01,    // radio bridge -> Pi: the handheld's buttons, one per ESP-NOW packet
    LcdText = 0x02,    // Pi -> radio bridge -> handheld: the 16x2 LCD
    Heartbeat = 0x03,  // both ways on both links
    Thrusters = 0x10,  // Pi -> I/O board: ESC pulses and direction relays
    Applied = 0x11,    // I/O board -> Pi: what the board drives now
    Servo = 0x12,      // Pi -> I/O board: the gripper servo's pulse
    Sensors = 0x20,    // I/O board -> Pi: DHT11, battery, leak probe
};

// Handheld buttons, a bit each (bit 0 first); what a bit does is the gateway's config.
struct ButtonsMsg {
    static constexpr MessageType kType = MessageType::Buttons;
    std::uint16_t buttons = 0;
    std::int8_t rssi_dbm = 0;  // of the ESP-NOW packet, as the vehicle's ESP8266 received it
    std::uint8_t boot_id = 0;  // the handheld's, new at each power-up; 0: it does not send one
    static constexpr std::size_t kSize = 4;
    std::vector<std::uint8_t> payload() const;
    static std::optional<ButtonsMsg> parse(std::span<const std::uint8_t> p);
};

struct LcdTextMsg {
    static constexpr MessageType kType = MessageType::LcdText;
    static constexpr std::size_t kColumns = 16;
    std::string line1, line2;  // printable ASCII, space-padded to 16
    std::uint8_t flags = 0;    // bit 0 armed, bit 1 the handheld is in control, bit 2 failsafe
    static constexpr std::size_t kSize = 2 * kColumns + 1;
    std::vector<std::uint8_t> payload() const;
    static std::optional<LcdTextMsg> parse(std::span<const std::uint8_t> p);
};

struct HeartbeatMsg {
    static constexpr MessageType kType = MessageType::Heartbeat;
    std::uint32_t uptime_ms = 0;
    std::uint8_t state = 0;  // the board: 0 following the Pi, 1 neutral by its 0.5 s rule, 2 never heard the Pi; others 0
    static constexpr std::size_t kSize = 5;
    std::vector<std::uint8_t> payload() const;
    static std::optional<HeartbeatMsg> parse(std::span<const std::uint8_t> p);
};

// ESC pulses for up to 8 outputs, in the board's channel order, and a direction-relay bit per
// output (bit i set: relay i energised, the paper's build reverses a one-way ESC with it).
struct ThrustersMsg {
    static constexpr MessageType kType = MessageType::Thrusters;
    static constexpr std::size_t kChannels = 8;
    std::uint8_t count = 0;                        // outputs in use, <= 8
    std::array<std::uint16_t, kChannels> pulse_us{};  // unused ones 0
    std::uint8_t relays = 0;
    static constexpr std::size_t kSize = 1 + 2 * kChannels + 1;
    std::vector<std::uint8_t> payload() const;
    static std::optional<ThrustersMsg> parse(std::span<const std::uint8_t> p);
};

// The board's own report of what it drives, same layout as Thrusters plus why.
struct AppliedMsg {
    static constexpr MessageType kType = MessageType::Applied;
    ThrustersMsg outputs;
    std::uint8_t neutral_reason = 0;  // 0 following the Pi, 1 no valid frame for 0.5 s, 2 never heard
    static constexpr std::size_t kSize = ThrustersMsg::kSize + 1;
    std::vector<std::uint8_t> payload() const;
    static std::optional<AppliedMsg> parse(std::span<const std::uint8_t> p);
};

struct ServoMsg {
    static constexpr MessageType kType = MessageType::Servo;
    std::uint8_t channel = 0;
    std::uint16_t pulse_us = 0;
    static constexpr std::size_t kSize = 3;
    std::vector<std::uint8_t> payload() const;
    static std::optional<ServoMsg> parse(std::span<const std::uint8_t> p);
};

// Raw readings; sensing judges them (debounce, thresholds) as it does its own sensors'.
struct SensorsMsg {
    static constexpr MessageType kType = MessageType::Sensors;
    std::int16_t temperature_dc = 0;   // 0.1 degC
    std::uint16_t humidity_dpct = 0;   // 0.1 % RH
    std::uint16_t battery_mv = 0;
    std::int16_t current_ma = 0;       // + discharging
    std::uint8_t leak_wet = 0;         // 1: the probe is wet
    std::uint8_t valid = 0;            // bit 0 DHT11 read ok, bit 1 battery ok, bit 2 leak probe ok
    static constexpr std::size_t kSize = 10;
    std::vector<std::uint8_t> payload() const;
    static std::optional<SensorsMsg> parse(std::span<const std::uint8_t> p);
};

template <class Msg>
Frame to_frame(const Msg& m, std::uint16_t seq) {
    return Frame{static_cast<std::uint8_t>(Msg::kType), seq, m.payload()};
}

template <class Msg>
std::optional<Msg> parse_as(const Frame& f) {
    if (f.type != static_cast<std::uint8_t>(Msg::kType)) {
        return std::nullopt;
    }
    return Msg::parse(f.payload);
}

// The board's rule, also honoured by tritonz mcu-emulator: no valid Thrusters frame for this
// long and every ESC goes to neutral, relays off, until the next valid Thrusters frame.
inline constexpr std::uint32_t kBoardSilenceMs = 500;

}  // namespace tritonz::serial
