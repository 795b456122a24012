#pragma once
// The I/O board's behaviour as gateway/PROTOCOL.md states it, for `tritonz mcu-emulator`: what
// it drives after each frame and as time passes. Plain logic on an injected time, so the 0.5 s
// rule is unit-tested to the millisecond.

#include <cstdint>
#include <optional>

#include "tritonz/common/clock.hpp"
#include "tritonz/common/serial_protocol.hpp"

namespace tritonz::cli {

class McuBoard {
public:
    enum class Reason : std::uint8_t { Following = 0, Silence = 1, NeverHeard = 2 };
    explicit McuBoard(std::uint16_t neutral_us = 1500) : neutral_us_(neutral_us) { go_neutral(Reason::NeverHeard); }

    // A frame that passed its CRC. True when it changed what the board drives.
    bool on_frame(const serial::Frame& f, TimePoint now);
    // The rule: true when it just made everything neutral.
    bool tick(TimePoint now);

    const serial::ThrustersMsg& outputs() const { return outputs_; }
    Reason reason() const { return reason_; }
    std::optional<std::uint16_t> servo_us() const { return servo_us_; }
    std::uint64_t thruster_frames() const { return thruster_frames_; }
    std::uint64_t old_frames() const { return old_frames_; }
    std::optional<TimePoint> last_thrusters() const { return last_thrusters_; }
    serial::AppliedMsg applied() const { return {outputs_, static_cast<std::uint8_t>(reason_)}; }

private:
    void go_neutral(Reason why);
    std::uint16_t neutral_us_;
    serial::ThrustersMsg outputs_;
    Reason reason_ = Reason::NeverHeard;
    std::optional<TimePoint> last_thrusters_;
    serial::SequenceTracker thrusters_seq_, servo_seq_;
    std::optional<std::uint16_t> servo_us_;
    std::uint64_t thruster_frames_ = 0, old_frames_ = 0;
};

}  // namespace tritonz::cli
