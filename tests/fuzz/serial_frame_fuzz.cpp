// libFuzzer target over the serial frame decoder and every message parser: the path of each
// byte the radio bridge or the I/O board sends. Properties checked beyond "no crash, no
// sanitizer report": every frame handed out passed its CRC (re-encoding it and decoding again
// gives the same frame), no payload is over the limit, and feeding the input whole or in
// arbitrary pieces gives the same frames (a UART delivers bytes in any grouping).
// Seeds: the worked examples of gateway/PROTOCOL.md (run.sh extracts them).
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "tritonz/common/serial_protocol.hpp"

using namespace tritonz::serial;

namespace {
void check(bool ok) {
    if (!ok) {
        std::abort();
    }
}

void parse_every_type(const Frame& f) {
    (void)parse_as<ButtonsMsg>(f);
    (void)parse_as<LcdTextMsg>(f);
    (void)parse_as<HeartbeatMsg>(f);
    (void)parse_as<ThrustersMsg>(f);
    (void)parse_as<AppliedMsg>(f);
    (void)parse_as<ServoMsg>(f);
    (void)parse_as<SensorsMsg>(f);
    if (const auto t = ThrustersMsg::parse(f.payload)) {
        check(t->count <= ThrustersMsg::kChannels);
    }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::uint8_t> input(data, size);
    std::vector<Frame> whole;
    FrameDecoder d;
    d.feed(input, [&](const Frame& f) {
        check(f.payload.size() <= kMaxPayload);
        const auto wire = encode_frame(f);
        FrameDecoder again;
        int n = 0;
        again.feed(wire, [&](const Frame& g) {
            ++n;
            check(g.type == f.type && g.seq == f.seq && g.payload == f.payload);
        });
        check(n == 1);
        parse_every_type(f);
        whole.push_back(f);
    });
    // The same bytes in pieces whose sizes come from the input itself.
    FrameDecoder pieces;
    std::size_t i = 0, k = 0;
    while (i < size) {
        const std::size_t len = 1 + (size > 0 ? data[(k++ * 7) % size] % 17 : 0);
        const std::size_t take = std::min(len, size - i);
        pieces.feed(input.subspan(i, take), [&](const Frame& f) {
            check(k > 0);
            check(!whole.empty());
            const Frame& w = whole.front();
            check(w.type == f.type && w.seq == f.seq && w.payload == f.payload);
            whole.erase(whole.begin());
        });
        i += take;
    }
    check(whole.empty());
    check(pieces.stats().rejected() == d.stats().rejected());
    // Arbitrary bytes as the payload of a frame of each type: the parsers see what a sender
    // with a valid CRC but a wrong layout could send.
    if (size >= 1 && size - 1 <= kMaxPayload) {
        Frame f{data[0], 1, std::vector<std::uint8_t>(data + 1, data + size)};
        parse_every_type(f);
        for (std::uint8_t t : {0x01, 0x02, 0x03, 0x10, 0x11, 0x12, 0x20}) {
            f.type = t;
            parse_every_type(f);
        }
    }
    return 0;
}
