#pragma once
// The `mcu` backend: ESC pulses to the I/O board (the paper's Arduino Mega) as Thrusters frames
// on a serial port (gateway/PROTOCOL.md), one per control cycle. The board goes neutral by its
// own rule when frames stop for 0.5 s, so a propulsion that dies, hangs or loses the USB cable
// leaves the motors stopped without any help from this process.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tritonz/common/config.hpp"
#include "tritonz/common/serial_protocol.hpp"
#include "tritonz/hardware/serial_port.hpp"
#include "tritonz/propulsion/pwm_mapping.hpp"
#include "tritonz/propulsion/pwm_output.hpp"

namespace tritonz::propulsion {

// Pulse widths in frame order to the board's Thrusters message. Pure, so the relay sequencing is
// unit-tested: a relay changes only in a frame whose pulse for that motor is at stop, and the
// motor gets its pulse in the next frame.
class McuFrameMapper {
public:
    McuFrameMapper(std::vector<ThrusterChannel> channels, PwmRange range, McuConfig config);
    serial::ThrustersMsg map(const std::vector<std::uint16_t>& pulse_us);
    serial::ThrustersMsg neutral() const;

private:
    std::vector<ThrusterChannel> channels_;
    PwmRange range_;
    McuConfig config_;
    std::uint8_t count_ = 0;
    std::uint8_t relays_ = 0;
};

class McuOutput final : public PwmOutput {
public:
    // Opens the port and sends neutral. Throws OutputError naming the device.
    McuOutput(const McuConfig& config, std::vector<ThrusterChannel> channels, PwmRange range);
    ~McuOutput() override;  // neutral, as the last frame
    void write(const std::vector<std::uint16_t>& pulse_us) override;
    std::string name() const override { return "mcu"; }

private:
    void send(const serial::ThrustersMsg& m);
    hardware::SerialPort port_;
    McuFrameMapper mapper_;
    std::uint16_t seq_ = 0;
};

}  // namespace tritonz::propulsion
