#include "tritonz/gateway/handheld_receiver.hpp"

namespace tritonz::gateway {

std::optional<ReceivedButtons> HandheldReceiver::on_buttons(TimePoint now, std::uint16_t seq, const serial::ButtonsMsg& m) {
    const auto verdict = quality_.on_frame(now, seq, m.boot_id, m.rssi_dbm);
    if (!verdict.act) {
        return std::nullopt;
    }
    if (verdict.fresh_start != FreshStart::None) {
        mapping_.start_afresh();
    }
    return ReceivedButtons{mapping_.translate(m.buttons), verdict.fresh_start};
}

}  // namespace tritonz::gateway
