#pragma once
// The one framing every TritonZ serial link uses (the radio bridge, the I/O board): a frame is
//   version u8 | type u8 | seq u16 LE | payload (0-64 bytes) | CRC-16/CCITT-FALSE u16 LE
// COBS-encoded, so it holds no zero byte, then one 0x00 delimiter. A microcontroller builds it
// with a byte buffer and two small loops; gateway/PROTOCOL.md is the byte-level reference.
// Nothing here does I/O: the decoder takes bytes as they arrive and hands out whole frames.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tritonz::serial {

inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::size_t kMaxPayload = 64;
inline constexpr std::size_t kHeaderSize = 4;  // version, type, seq
inline constexpr std::size_t kCrcSize = 2;
inline constexpr std::size_t kMaxDecoded = kHeaderSize + kMaxPayload + kCrcSize;
// COBS adds one byte per 254 and the leading code byte; the delimiter is not counted.
inline constexpr std::size_t kMaxEncoded = kMaxDecoded + 1 + kMaxDecoded / 254;

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, not reflected, xorout 0; check("123456789") = 0x29B1.
std::uint16_t crc16_ccitt_false(std::span<const std::uint8_t> bytes);

// Consistent Overhead Byte Stuffing (Cheshire and Baker, 1999), without the delimiter.
std::vector<std::uint8_t> cobs_encode(std::span<const std::uint8_t> bytes);
// nullopt when `encoded` is not valid COBS (a zero inside, a code byte running past the end).
std::optional<std::vector<std::uint8_t>> cobs_decode(std::span<const std::uint8_t> encoded);

struct Frame {
    std::uint8_t type = 0;
    std::uint16_t seq = 0;
    std::vector<std::uint8_t> payload;
};

// The bytes on the wire, delimiter included. Throws std::invalid_argument past kMaxPayload.
std::vector<std::uint8_t> encode_frame(const Frame& frame);

// Why bytes were thrown away: each is counted, none ever becomes a frame.
struct DecodeStats {
    std::uint64_t frames = 0;       // good frames handed out
    std::uint64_t crc_errors = 0;   // decoded but the CRC did not match
    std::uint64_t cobs_errors = 0;  // not valid COBS
    std::uint64_t too_short = 0;    // under header + CRC
    std::uint64_t oversized = 0;    // no delimiter within kMaxEncoded bytes
    std::uint64_t bad_version = 0;  // CRC fine, another protocol version
    std::uint64_t bytes_dropped = 0;
    std::uint64_t rejected() const { return crc_errors + cobs_errors + too_short + oversized + bad_version; }
};

// Byte stream in, frames out. After any garbage it resynchronises at the next 0x00. A frame
// longer than kMaxEncoded is dropped whole: its bytes are discarded up to the next delimiter.
class FrameDecoder {
public:
    using Handler = std::function<void(const Frame&)>;
    void feed(std::span<const std::uint8_t> bytes, const Handler& on_frame);
    // Forgets a half-received frame (the device went away mid-frame); the counts go on.
    void drop_partial() {
        buffer_.clear();
        overflowed_ = false;
    }
    const DecodeStats& stats() const { return stats_; }

private:
    void finish(const Handler& on_frame);
    std::vector<std::uint8_t> buffer_;
    bool overflowed_ = false;
    DecodeStats stats_;
};

// What one sequence number says about the link, against the newest accepted. Numbers are 16-bit
// and wrap. Up to kOldWindow behind the newest (a duplicate, a replay, a late frame) is Old and
// must not act; up to kMaxGap ahead is a Gap of lost frames; anything else means the sender
// restarted its count (a rebooted handheld), which is accepted and starts afresh.
class SequenceTracker {
public:
    static constexpr std::uint16_t kOldWindow = 256;
    static constexpr std::uint16_t kMaxGap = 1000;
    enum class Verdict { First, Next, Gap, Old, Restart };
    struct Result {
        Verdict verdict;
        std::uint32_t lost = 0;  // frames skipped, for Gap
        bool fresh() const { return verdict != Verdict::Old; }
    };
    Result observe(std::uint16_t seq);
    void reset() { last_.reset(); }

private:
    std::optional<std::uint16_t> last_;
};

// Little-endian fields at fixed offsets: how every payload is laid out.
class PayloadWriter {
public:
    PayloadWriter& u8(std::uint8_t v);
    PayloadWriter& i8(std::int8_t v) { return u8(static_cast<std::uint8_t>(v)); }
    PayloadWriter& u16(std::uint16_t v);
    PayloadWriter& i16(std::int16_t v) { return u16(static_cast<std::uint16_t>(v)); }
    PayloadWriter& u32(std::uint32_t v);
    PayloadWriter& text(std::string_view s, std::size_t width);  // space-padded, cut to width
    const std::vector<std::uint8_t>& bytes() const { return bytes_; }

private:
    std::vector<std::uint8_t> bytes_;
};

// Reads what PayloadWriter wrote; ok() is false once a read ran past the end.
class PayloadReader {
public:
    explicit PayloadReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
    std::uint8_t u8();
    std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
    std::uint16_t u16();
    std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
    std::uint32_t u32();
    std::string text(std::size_t width);
    bool ok() const { return ok_; }

private:
    std::span<const std::uint8_t> bytes_;
    std::size_t at_ = 0;
    bool ok_ = true;
};

}  // namespace tritonz::serial
