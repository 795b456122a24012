#include "mcu_board.hpp"

#include <algorithm>

namespace tritonz::cli {

void McuBoard::go_neutral(Reason why) {
    const std::uint8_t count = outputs_.count;
    outputs_ = serial::ThrustersMsg{};
    outputs_.count = count;
    for (std::size_t i = 0; i < count; ++i) {
        outputs_.pulse_us[i] = neutral_us_;
    }
    reason_ = why;
}

bool McuBoard::on_frame(const serial::Frame& f, TimePoint now) {
    if (const auto t = serial::parse_as<serial::ThrustersMsg>(f)) {
        if (!thrusters_seq_.observe(f.seq).fresh()) {
            ++old_frames_;  // a replay must neither drive nor keep the motors alive
            return false;
        }
        ++thruster_frames_;
        last_thrusters_ = now;
        serial::ThrustersMsg next = *t;
        for (std::size_t i = 0; i < next.count; ++i) {
            next.pulse_us[i] = std::clamp<std::uint16_t>(next.pulse_us[i], 1000, 2000);
        }
        const bool changed = next.pulse_us != outputs_.pulse_us || next.relays != outputs_.relays ||
                             next.count != outputs_.count || reason_ != Reason::Following;
        outputs_ = next;
        reason_ = Reason::Following;
        return changed;
    }
    if (const auto s = serial::parse_as<serial::ServoMsg>(f)) {
        if (!servo_seq_.observe(f.seq).fresh()) {
            ++old_frames_;
            return false;
        }
        const auto us = std::clamp<std::uint16_t>(s->pulse_us, 500, 2500);
        const bool changed = servo_us_ != us;
        servo_us_ = us;
        return changed;
    }
    return false;  // heartbeats and anything else: never keep the ESCs running
}

bool McuBoard::tick(TimePoint now) {
    if (reason_ == Reason::Following && last_thrusters_ &&
        now - *last_thrusters_ >= std::chrono::milliseconds(serial::kBoardSilenceMs)) {
        go_neutral(Reason::Silence);
        // The next Thrusters frame from a restarted sender starts a new count.
        thrusters_seq_.reset();
        return true;
    }
    return false;
}

}  // namespace tritonz::cli
