#include "tritonz/propulsion/mcu_output.hpp"

#include <algorithm>
#include <cstdlib>

namespace tritonz::propulsion {

McuConfig load_mcu_config(const ConfigSection& root) {
    McuConfig c;
    const auto m = root.section("mcu");
    c.device = m.text("device", c.device);
    c.baud = static_cast<int>(m.integer("baud", c.baud, 9600, 921600));
    c.relays = m.boolean("relays", c.relays);
    c.one_way_min_us = static_cast<std::uint16_t>(m.integer("one_way_min_us", c.one_way_min_us, 800, 1500));
    c.one_way_max_us = static_cast<std::uint16_t>(m.integer("one_way_max_us", c.one_way_max_us, 1500, 2200));
    return c;
}

McuFrameMapper::McuFrameMapper(std::vector<ThrusterChannel> channels, PwmRange range, McuConfig config)
    : channels_(std::move(channels)), range_(range), config_(config) {
    for (const auto& c : channels_) {
        if (c.channel < 0 || c.channel >= static_cast<int>(serial::ThrustersMsg::kChannels)) {
            throw OutputError("mcu backend: thruster " + c.name + " on channel " + std::to_string(c.channel) +
                              ", the I/O board has channels 0-7");
        }
        count_ = std::max<std::uint8_t>(count_, static_cast<std::uint8_t>(c.channel + 1));
    }
}

serial::ThrustersMsg McuFrameMapper::neutral() const {
    serial::ThrustersMsg m;
    m.count = count_;
    for (const auto& c : channels_) {
        m.pulse_us[static_cast<std::size_t>(c.channel)] = config_.relays ? config_.one_way_min_us : range_.neutral_us;
    }
    return m;
}

serial::ThrustersMsg McuFrameMapper::map(const std::vector<std::uint16_t>& pulse_us) {
    serial::ThrustersMsg m = neutral();
    for (std::size_t i = 0; i < channels_.size() && i < pulse_us.size(); ++i) {
        const auto ch = static_cast<std::size_t>(channels_[i].channel);
        if (!config_.relays) {
            m.pulse_us[ch] = pulse_us[i];
            continue;
        }
        // One-way ESC: the pulse is the magnitude, the relay the sign.
        const int offset = static_cast<int>(pulse_us[i]) - static_cast<int>(range_.neutral_us);
        const int span = offset >= 0 ? range_.max_us - range_.neutral_us : range_.neutral_us - range_.min_us;
        const double magnitude = span > 0 ? std::min(1.0, std::abs(offset) / static_cast<double>(span)) : 0.0;
        const auto bit = static_cast<std::uint8_t>(1U << ch);
        const bool want_reverse = offset < 0;
        const bool reversed = (relays_ & bit) != 0;
        if (offset != 0 && want_reverse != reversed) {
            // Switching a relay under current burns its contacts: stop this frame, flip it, and
            // drive from the next.
            relays_ = static_cast<std::uint8_t>(relays_ ^ bit);
            m.pulse_us[ch] = config_.one_way_min_us;
            continue;
        }
        m.pulse_us[ch] = static_cast<std::uint16_t>(config_.one_way_min_us +
                                                    magnitude * (config_.one_way_max_us - config_.one_way_min_us) + 0.5);
    }
    m.relays = relays_;
    return m;
}

McuOutput::McuOutput(const McuConfig& config, std::vector<ThrusterChannel> channels, PwmRange range)
    : port_(config.device, config.baud), mapper_(std::move(channels), range, config) {
    // A lone delimiter first ends any half frame the board holds from before.
    port_.write_all(std::vector<std::uint8_t>{0});
    send(mapper_.neutral());
}

McuOutput::~McuOutput() {
    try {
        send(mapper_.neutral());
    } catch (const hardware::HardwareError&) {
        // The board is gone; its own 0.5 s rule has the motors stopped already.
    }
}

void McuOutput::send(const serial::ThrustersMsg& m) {
    try {
        port_.write_all(serial::encode_frame(serial::to_frame(m, ++seq_)));
    } catch (const hardware::DeviceGone& e) {
        throw OutputError(std::string("I/O board: ") + e.what());
    }
}

void McuOutput::write(const std::vector<std::uint16_t>& pulse_us) { send(mapper_.map(pulse_us)); }

}  // namespace tritonz::propulsion
