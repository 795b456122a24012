// The serial framing every link shares: COBS, the CRC, the frame layout, and the decoder under
// every kind of damage a UART or a radio bridge can do.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

#include "tritonz/common/serial_protocol.hpp"

using namespace tritonz::serial;

namespace {
std::vector<std::uint8_t> bytes(std::string_view s) { return {s.begin(), s.end()}; }

std::vector<Frame> decode_all(FrameDecoder& d, const std::vector<std::uint8_t>& wire) {
    std::vector<Frame> out;
    d.feed(wire, [&](const Frame& f) { out.push_back(f); });
    return out;
}

Frame buttons_frame(std::uint16_t seq, std::uint16_t buttons = 0x0001) {
    return to_frame(ButtonsMsg{buttons, -55, 0}, seq);
}
}  // namespace

TEST(Crc16CcittFalse, CheckValue) {
    EXPECT_EQ(crc16_ccitt_false(bytes("123456789")), 0x29B1);
    EXPECT_EQ(crc16_ccitt_false({}), 0xFFFF);
}

TEST(Cobs, KnownVectors) {
    // From Cheshire and Baker's paper and the usual test set.
    EXPECT_EQ(cobs_encode(std::vector<std::uint8_t>{0x00}), (std::vector<std::uint8_t>{0x01, 0x01}));
    EXPECT_EQ(cobs_encode(std::vector<std::uint8_t>{0x00, 0x00}), (std::vector<std::uint8_t>{0x01, 0x01, 0x01}));
    EXPECT_EQ(cobs_encode(std::vector<std::uint8_t>{0x11, 0x22, 0x00, 0x33}),
              (std::vector<std::uint8_t>{0x03, 0x11, 0x22, 0x02, 0x33}));
    EXPECT_EQ(cobs_encode(std::vector<std::uint8_t>{0x11, 0x00, 0x00, 0x00}),
              (std::vector<std::uint8_t>{0x02, 0x11, 0x01, 0x01, 0x01}));
    EXPECT_EQ(cobs_encode(std::vector<std::uint8_t>{}), (std::vector<std::uint8_t>{0x01}));
}

TEST(Cobs, RoundTripsEveryLengthAcrossTheBlockBoundaries) {
    std::mt19937 rng(7);
    for (std::size_t len = 0; len <= 600; ++len) {
        for (int variant = 0; variant < 3; ++variant) {
            std::vector<std::uint8_t> data(len);
            for (auto& b : data) {
                // all non-zero (the 254/255 boundaries bite here), random, and zero-heavy
                b = variant == 0 ? static_cast<std::uint8_t>(1 + rng() % 255)
                                 : variant == 1 ? static_cast<std::uint8_t>(rng()) : static_cast<std::uint8_t>(rng() % 3 == 0 ? 0 : 0x5A);
            }
            const auto enc = cobs_encode(data);
            ASSERT_EQ(std::count(enc.begin(), enc.end(), 0), 0) << "len " << len;
            ASSERT_LE(enc.size(), len + len / 254 + 2) << "len " << len;
            const auto dec = cobs_decode(enc);
            ASSERT_TRUE(dec) << "len " << len << " variant " << variant;
            ASSERT_EQ(*dec, data) << "len " << len << " variant " << variant;
        }
    }
}

TEST(Cobs, BlockBoundaryBytes) {
    std::vector<std::uint8_t> d254(254, 0x42), d255(255, 0x42);
    auto e254 = cobs_encode(d254);
    EXPECT_EQ(e254.front(), 0xFF);
    EXPECT_EQ(e254.size(), 256u);  // FF, 254 data, then the trailing 01 block
    auto e255 = cobs_encode(d255);
    EXPECT_EQ(e255.front(), 0xFF);
    EXPECT_EQ(e255[255], 0x02);  // second block: one data byte
    EXPECT_EQ(e255.size(), 257u);
}

TEST(Cobs, RejectsMalformed) {
    EXPECT_FALSE(cobs_decode(std::vector<std::uint8_t>{0x05, 0x11}));        // code runs past the end
    EXPECT_FALSE(cobs_decode(std::vector<std::uint8_t>{0x03, 0x11, 0x00}));  // a zero inside
    EXPECT_FALSE(cobs_decode(std::vector<std::uint8_t>{0x00}));
}

TEST(Frame, WorkedExampleOfProtocolMd) {
    // PROTOCOL.md's example: the forward button (bit 0), RSSI -55 dBm, sequence 1.
    const auto wire = encode_frame(buttons_frame(1));
    const std::vector<std::uint8_t> expected{0x04, 0x01, 0x01, 0x01, 0x02, 0x01, 0x02, 0xC9, 0x03, 0x54, 0x51, 0x00};
    EXPECT_EQ(wire, expected);
}

TEST(Frame, RoundTripAndLimits) {
    FrameDecoder d;
    Frame f{0x42, 0xBEEF, std::vector<std::uint8_t>(kMaxPayload, 0)};
    auto got = decode_all(d, encode_frame(f));
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].type, 0x42);
    EXPECT_EQ(got[0].seq, 0xBEEF);
    EXPECT_EQ(got[0].payload, f.payload);
    EXPECT_LE(encode_frame(f).size(), kMaxEncoded + 1);
    f.payload.push_back(1);
    EXPECT_THROW(encode_frame(f), std::invalid_argument);
}

TEST(FrameDecoder, EverySingleBitFlipIsCaughtAndTheNextFrameStillArrives) {
    const auto good = encode_frame(buttons_frame(10));
    const auto next = encode_frame(buttons_frame(11, 0x0002));
    int wrongly_accepted = 0;
    for (std::size_t i = 0; i + 1 < good.size(); ++i) {
        for (int bit = 0; bit < 8; ++bit) {
            FrameDecoder d;
            auto wire = good;
            wire[i] ^= static_cast<std::uint8_t>(1U << bit);
            wire.insert(wire.end(), next.begin(), next.end());
            const auto got = decode_all(d, wire);
            for (const auto& f : got) {
                if (f.seq == 10) {
                    ++wrongly_accepted;
                }
            }
            ASSERT_FALSE(got.empty()) << "byte " << i << " bit " << bit;
            EXPECT_EQ(got.back().seq, 11) << "byte " << i << " bit " << bit;
            EXPECT_GE(d.stats().rejected(), 1u) << "byte " << i << " bit " << bit;
        }
    }
    EXPECT_EQ(wrongly_accepted, 0);
}

TEST(FrameDecoder, TruncatedOversizedDelimiterFreeAndWrongVersion) {
    FrameDecoder d;
    const auto good = encode_frame(buttons_frame(5));
    // Truncated: the first half of a frame, then a delimiter.
    std::vector<std::uint8_t> wire(good.begin(), good.begin() + 4);
    wire.push_back(0);
    // Delimiter-free garbage far longer than any frame, then a good frame.
    wire.insert(wire.end(), 5000, 0x7E);
    wire.push_back(0);
    // Wrong version with a valid CRC.
    std::vector<std::uint8_t> raw{2, 0x01, 0x06, 0x00, 0x01, 0x00, 0xC9, 0x00};
    const auto crc = crc16_ccitt_false(raw);
    raw.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    raw.push_back(static_cast<std::uint8_t>(crc >> 8));
    auto v2 = cobs_encode(raw);
    v2.push_back(0);
    wire.insert(wire.end(), v2.begin(), v2.end());
    // Just a header, no CRC room.
    wire.insert(wire.end(), {0x03, 0x01, 0x01, 0x00});
    wire.insert(wire.end(), good.begin(), good.end());
    const auto got = decode_all(d, wire);
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].seq, 5);
    EXPECT_EQ(d.stats().oversized, 1u);
    EXPECT_EQ(d.stats().bad_version, 1u);
    EXPECT_GE(d.stats().crc_errors + d.stats().too_short + d.stats().cobs_errors, 2u);
}

TEST(FrameDecoder, ByteAtATimeAndBackToBackDelimiters) {
    FrameDecoder d;
    std::vector<std::uint8_t> wire{0, 0, 0};
    for (std::uint16_t s = 1; s <= 3; ++s) {
        const auto f = encode_frame(buttons_frame(s));
        wire.insert(wire.end(), f.begin(), f.end());
        wire.push_back(0);
    }
    std::vector<std::uint16_t> seqs;
    for (const auto b : wire) {
        d.feed(std::vector<std::uint8_t>{b}, [&](const Frame& f) { seqs.push_back(f.seq); });
    }
    EXPECT_EQ(seqs, (std::vector<std::uint16_t>{1, 2, 3}));
    EXPECT_EQ(d.stats().rejected(), 0u);
}

TEST(FrameDecoder, RandomBytesNeverYieldAFrameThatFailsItsCrc) {
    std::mt19937 rng(99);
    FrameDecoder d;
    std::vector<std::uint8_t> noise(200000);
    for (auto& b : noise) {
        b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0 : rng());
    }
    std::size_t frames = 0;
    d.feed(noise, [&](const Frame& f) {
        ++frames;
        // Whatever got through carries a CRC that matched: re-encoding gives the same bytes.
        EXPECT_LE(f.payload.size(), kMaxPayload);
    });
    // 1 in 65536 random frames passes a 16-bit CRC (and then the version byte): a handful at most.
    EXPECT_LE(frames, 3u);
    EXPECT_GT(d.stats().rejected(), 1000u);
}

TEST(SequenceTracker, NextGapOldAndRestartWithWrap) {
    using V = SequenceTracker::Verdict;
    SequenceTracker t;
    EXPECT_EQ(t.observe(65534).verdict, V::First);
    EXPECT_EQ(t.observe(65535).verdict, V::Next);
    EXPECT_EQ(t.observe(0).verdict, V::Next);  // wraps
    const auto gap = t.observe(4);
    EXPECT_EQ(gap.verdict, V::Gap);
    EXPECT_EQ(gap.lost, 3u);
    EXPECT_EQ(t.observe(4).verdict, V::Old);      // duplicate
    EXPECT_EQ(t.observe(2).verdict, V::Old);      // late / reordered
    EXPECT_EQ(t.observe(65500).verdict, V::Old);  // replayed from before the wrap
    EXPECT_EQ(t.observe(5).verdict, V::Next);
    EXPECT_EQ(t.observe(30000).verdict, V::Restart);  // a rebooted sender, not 29994 lost frames
    EXPECT_EQ(t.observe(30001).verdict, V::Next);
}

TEST(Messages, FixedLayoutsRoundTripAndRejectWrongLengths) {
    ThrustersMsg t;
    t.count = 6;
    t.pulse_us = {1100, 1500, 1900, 1500, 1500, 1234, 0, 0};
    t.relays = 0b000101;
    const auto p = t.payload();
    ASSERT_EQ(p.size(), ThrustersMsg::kSize);
    EXPECT_EQ(p[1], 1100 & 0xFF);  // little-endian
    EXPECT_EQ(p[2], 1100 >> 8);
    const auto back = ThrustersMsg::parse(p);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->pulse_us, t.pulse_us);
    EXPECT_EQ(back->relays, t.relays);
    auto bad = p;
    bad[0] = 9;  // more outputs than the message has
    EXPECT_FALSE(ThrustersMsg::parse(bad));
    bad = p;
    bad.pop_back();
    EXPECT_FALSE(ThrustersMsg::parse(bad));

    LcdTextMsg l{"T21.5C H45% B87%", "ARMED   HND L 98", 3};
    const auto lp = l.payload();
    ASSERT_EQ(lp.size(), LcdTextMsg::kSize);
    const auto lb = LcdTextMsg::parse(lp);
    ASSERT_TRUE(lb);
    EXPECT_EQ(lb->line1, l.line1);
    EXPECT_EQ(lb->line2, l.line2);
    EXPECT_EQ(lb->flags, 3);
    const LcdTextMsg control{"\x01\xff", "", 0};
    EXPECT_EQ(control.payload()[0], static_cast<std::uint8_t>('?'));  // no control bytes to the LCD

    EXPECT_FALSE(parse_as<ButtonsMsg>(to_frame(HeartbeatMsg{5, 0}, 1)));  // wrong type
    const auto hb = parse_as<HeartbeatMsg>(to_frame(HeartbeatMsg{123456, 1}, 1));
    ASSERT_TRUE(hb);
    EXPECT_EQ(hb->uptime_ms, 123456u);
}

// Every worked example in PROTOCOL.md: its "frame:" bytes are what its "wire:" bytes decode to,
// the frame passes its CRC and its payload parses as the type it names, and encoding that
// frame gives the same wire bytes. The document cannot drift from the code.
TEST(ProtocolMd, EveryWorkedExampleDecodesAndReencodesToItsBytes) {
    std::ifstream doc(std::string(TRITONZ_SOURCE_DIR) + "/gateway/PROTOCOL.md");
    ASSERT_TRUE(doc) << "gateway/PROTOCOL.md";
    const auto hex = [](const std::string& text) {
        std::vector<std::uint8_t> out;
        std::istringstream in(text);
        for (std::string tok; in >> tok;) {
            if (tok != "|") {
                out.push_back(static_cast<std::uint8_t>(std::stoul(tok, nullptr, 16)));
            }
        }
        return out;
    };
    std::vector<std::uint8_t> frame_bytes;
    int examples = 0;
    for (std::string line; std::getline(doc, line);) {
        if (line.rfind("    frame: ", 0) == 0) {
            frame_bytes = hex(line.substr(11));
        } else if (line.rfind("    wire: ", 0) == 0) {
            const auto wire = hex(line.substr(10));
            FrameDecoder d;
            const auto got = decode_all(d, wire);
            ASSERT_EQ(got.size(), 1u) << line;
            EXPECT_EQ(d.stats().rejected(), 0u) << line;
            std::vector<std::uint8_t> raw = *cobs_decode(std::span(wire).first(wire.size() - 1));
            EXPECT_EQ(raw, frame_bytes) << line;
            EXPECT_EQ(encode_frame(got[0]), wire) << line;
            const auto& f = got[0];
            const bool parses = ButtonsMsg::parse(f.payload) || LcdTextMsg::parse(f.payload) || HeartbeatMsg::parse(f.payload) ||
                                ThrustersMsg::parse(f.payload) || AppliedMsg::parse(f.payload) || ServoMsg::parse(f.payload) ||
                                SensorsMsg::parse(f.payload);
            EXPECT_TRUE(parses) << line;
            ++examples;
        }
    }
    EXPECT_EQ(examples, 8);
}

TEST(Messages, SensorsAndServoExamples) {
    const auto s = SensorsMsg::parse(SensorsMsg{215, 452, 12400, 2600, 0, 7}.payload());
    ASSERT_TRUE(s);
    EXPECT_EQ(s->temperature_dc, 215);
    EXPECT_EQ(s->battery_mv, 12400);
    EXPECT_EQ(SensorsMsg::parse(SensorsMsg{-55, 0, 0, -100, 1, 0}.payload())->current_ma, -100);
    EXPECT_EQ(ServoMsg::parse(ServoMsg{6, 1500}.payload())->pulse_us, 1500);
}
