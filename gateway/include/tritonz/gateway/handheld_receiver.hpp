#pragma once
// What one Buttons frame from the radio does: LinkQuality judges it (act or not, a fresh start
// or not), the mapping starts afresh when told, then translates the buttons. The gateway node
// only sends what comes out; this is where PROTOCOL.md's "Starting afresh" rule is kept.

#include <optional>

#include "tritonz/common/serial_protocol.hpp"
#include "tritonz/gateway/handheld_mapping.hpp"
#include "tritonz/gateway/link_quality.hpp"

namespace tritonz::gateway {

struct ReceivedButtons {
    HandheldIntent intent;
    FreshStart fresh_start = FreshStart::None;
};

class HandheldReceiver {
public:
    HandheldReceiver(const MappingConfig& mapping, Duration quality_window, Duration silence_timeout)
        : mapping_(mapping), quality_(quality_window, silence_timeout) {}
    // nullopt: not to be acted on (a duplicate, a replay, a late frame).
    std::optional<ReceivedButtons> on_buttons(TimePoint now, std::uint16_t seq, const serial::ButtonsMsg& m);
    void on_reopen() { quality_.on_reopen(); }
    LinkQuality& quality() { return quality_; }
    double gain() const { return mapping_.gain(); }

private:
    HandheldMapping mapping_;
    LinkQuality quality_;
};

}  // namespace tritonz::gateway
