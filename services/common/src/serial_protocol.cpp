#include "tritonz/common/serial_protocol.hpp"

namespace tritonz::serial {

namespace {
template <class Msg, class Read>
std::optional<Msg> parse_fixed(std::span<const std::uint8_t> p, Read read) {
    if (p.size() != Msg::kSize) {
        return std::nullopt;
    }
    PayloadReader r(p);
    Msg m = read(r);
    if (!r.ok()) {
        return std::nullopt;
    }
    return m;
}

void write_outputs(PayloadWriter& w, const ThrustersMsg& m) {
    w.u8(m.count);
    for (const auto us : m.pulse_us) {
        w.u16(us);
    }
    w.u8(m.relays);
}

ThrustersMsg read_outputs(PayloadReader& r) {
    ThrustersMsg m;
    m.count = r.u8();
    for (auto& us : m.pulse_us) {
        us = r.u16();
    }
    m.relays = r.u8();
    return m;
}
}  // namespace

std::vector<std::uint8_t> ButtonsMsg::payload() const {
    return PayloadWriter().u16(buttons).i8(rssi_dbm).u8(boot_id).bytes();
}

std::optional<ButtonsMsg> ButtonsMsg::parse(std::span<const std::uint8_t> p) {
    return parse_fixed<ButtonsMsg>(p, [](PayloadReader& r) {
        ButtonsMsg m;
        m.buttons = r.u16();
        m.rssi_dbm = r.i8();
        m.boot_id = r.u8();
        return m;
    });
}

std::vector<std::uint8_t> LcdTextMsg::payload() const {
    return PayloadWriter().text(line1, kColumns).text(line2, kColumns).u8(flags).bytes();
}

std::optional<LcdTextMsg> LcdTextMsg::parse(std::span<const std::uint8_t> p) {
    return parse_fixed<LcdTextMsg>(p, [](PayloadReader& r) {
        LcdTextMsg m;
        m.line1 = r.text(kColumns);
        m.line2 = r.text(kColumns);
        m.flags = r.u8();
        return m;
    });
}

std::vector<std::uint8_t> HeartbeatMsg::payload() const { return PayloadWriter().u32(uptime_ms).u8(state).bytes(); }

std::optional<HeartbeatMsg> HeartbeatMsg::parse(std::span<const std::uint8_t> p) {
    return parse_fixed<HeartbeatMsg>(p, [](PayloadReader& r) {
        HeartbeatMsg m;
        m.uptime_ms = r.u32();
        m.state = r.u8();
        return m;
    });
}

std::vector<std::uint8_t> ThrustersMsg::payload() const {
    PayloadWriter w;
    write_outputs(w, *this);
    return w.bytes();
}

std::optional<ThrustersMsg> ThrustersMsg::parse(std::span<const std::uint8_t> p) {
    auto m = parse_fixed<ThrustersMsg>(p, read_outputs);
    if (m && m->count > kChannels) {
        return std::nullopt;
    }
    return m;
}

std::vector<std::uint8_t> AppliedMsg::payload() const {
    PayloadWriter w;
    write_outputs(w, outputs);
    w.u8(neutral_reason);
    return w.bytes();
}

std::optional<AppliedMsg> AppliedMsg::parse(std::span<const std::uint8_t> p) {
    return parse_fixed<AppliedMsg>(p, [](PayloadReader& r) {
        AppliedMsg m;
        m.outputs = read_outputs(r);
        m.neutral_reason = r.u8();
        return m;
    });
}

std::vector<std::uint8_t> ServoMsg::payload() const { return PayloadWriter().u8(channel).u16(pulse_us).bytes(); }

std::optional<ServoMsg> ServoMsg::parse(std::span<const std::uint8_t> p) {
    return parse_fixed<ServoMsg>(p, [](PayloadReader& r) {
        ServoMsg m;
        m.channel = r.u8();
        m.pulse_us = r.u16();
        return m;
    });
}

std::vector<std::uint8_t> SensorsMsg::payload() const {
    return PayloadWriter().i16(temperature_dc).u16(humidity_dpct).u16(battery_mv).i16(current_ma).u8(leak_wet).u8(valid).bytes();
}

std::optional<SensorsMsg> SensorsMsg::parse(std::span<const std::uint8_t> p) {
    return parse_fixed<SensorsMsg>(p, [](PayloadReader& r) {
        SensorsMsg m;
        m.temperature_dc = r.i16();
        m.humidity_dpct = r.u16();
        m.battery_mv = r.u16();
        m.current_ma = r.i16();
        m.leak_wet = r.u8();
        m.valid = r.u8();
        return m;
    });
}

}  // namespace tritonz::serial
