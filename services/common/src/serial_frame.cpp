#include "tritonz/common/serial_frame.hpp"

#include <stdexcept>

namespace tritonz::serial {

std::uint16_t crc16_ccitt_false(std::span<const std::uint8_t> bytes) {
    std::uint16_t crc = 0xFFFF;
    for (const std::uint8_t b : bytes) {
        crc = static_cast<std::uint16_t>(crc ^ (b << 8));
        for (int i = 0; i < 8; ++i) {
            crc = (crc & 0x8000) != 0 ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021) : static_cast<std::uint16_t>(crc << 1);
        }
    }
    return crc;
}

std::vector<std::uint8_t> cobs_encode(std::span<const std::uint8_t> bytes) {
    std::vector<std::uint8_t> out;
    out.reserve(bytes.size() + bytes.size() / 254 + 2);
    std::size_t code_at = 0;
    out.push_back(0);  // placeholder for the first code byte
    std::uint8_t code = 1;
    for (const std::uint8_t b : bytes) {
        if (b == 0) {
            out[code_at] = code;
            code_at = out.size();
            out.push_back(0);
            code = 1;
            continue;
        }
        out.push_back(b);
        if (++code == 0xFF) {
            out[code_at] = code;
            code_at = out.size();
            out.push_back(0);
            code = 1;
        }
    }
    out[code_at] = code;
    return out;
}

std::optional<std::vector<std::uint8_t>> cobs_decode(std::span<const std::uint8_t> encoded) {
    std::vector<std::uint8_t> out;
    out.reserve(encoded.size());
    std::size_t i = 0;
    while (i < encoded.size()) {
        const std::uint8_t code = encoded[i++];
        if (code == 0 || i + code - 1 > encoded.size()) {
            return std::nullopt;
        }
        for (std::uint8_t k = 1; k < code; ++k) {
            if (encoded[i] == 0) {
                return std::nullopt;
            }
            out.push_back(encoded[i++]);
        }
        // A code below 0xFF stands for a zero, except the implied one after the last block.
        if (code != 0xFF && i < encoded.size()) {
            out.push_back(0);
        }
    }
    return out;
}

std::vector<std::uint8_t> encode_frame(const Frame& frame) {
    if (frame.payload.size() > kMaxPayload) {
        throw std::invalid_argument("serial frame payload of " + std::to_string(frame.payload.size()) +
                                    " bytes, the most is " + std::to_string(kMaxPayload));
    }
    std::vector<std::uint8_t> raw;
    raw.reserve(kHeaderSize + frame.payload.size() + kCrcSize);
    raw.push_back(kProtocolVersion);
    raw.push_back(frame.type);
    raw.push_back(static_cast<std::uint8_t>(frame.seq & 0xFF));
    raw.push_back(static_cast<std::uint8_t>(frame.seq >> 8));
    raw.insert(raw.end(), frame.payload.begin(), frame.payload.end());
    const std::uint16_t crc = crc16_ccitt_false(raw);
    raw.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    raw.push_back(static_cast<std::uint8_t>(crc >> 8));
    auto out = cobs_encode(raw);
    out.push_back(0);
    return out;
}

void FrameDecoder::feed(std::span<const std::uint8_t> bytes, const Handler& on_frame) {
    for (const std::uint8_t b : bytes) {
        if (b == 0) {
            finish(on_frame);
            continue;
        }
        if (overflowed_) {
            ++stats_.bytes_dropped;
            continue;
        }
        if (buffer_.size() == kMaxEncoded) {
            overflowed_ = true;
            ++stats_.oversized;
            stats_.bytes_dropped += buffer_.size() + 1;
            buffer_.clear();
            continue;
        }
        buffer_.push_back(b);
    }
}

void FrameDecoder::finish(const Handler& on_frame) {
    if (overflowed_) {
        overflowed_ = false;
        return;
    }
    if (buffer_.empty()) {
        return;  // back-to-back delimiters: senders may lead with one to flush a half frame
    }
    const auto drop = [&](std::uint64_t& counter) {
        ++counter;
        stats_.bytes_dropped += buffer_.size();
        buffer_.clear();
    };
    auto raw = cobs_decode(buffer_);
    if (!raw) {
        return drop(stats_.cobs_errors);
    }
    if (raw->size() < kHeaderSize + kCrcSize) {
        return drop(stats_.too_short);
    }
    const std::size_t body = raw->size() - kCrcSize;
    const auto wire_crc = static_cast<std::uint16_t>((*raw)[body] | ((*raw)[body + 1] << 8));
    if (crc16_ccitt_false(std::span(*raw).first(body)) != wire_crc) {
        return drop(stats_.crc_errors);
    }
    if ((*raw)[0] != kProtocolVersion) {
        return drop(stats_.bad_version);
    }
    Frame frame;
    frame.type = (*raw)[1];
    frame.seq = static_cast<std::uint16_t>((*raw)[2] | ((*raw)[3] << 8));
    frame.payload.assign(raw->begin() + kHeaderSize, raw->begin() + static_cast<std::ptrdiff_t>(body));
    buffer_.clear();
    ++stats_.frames;
    on_frame(frame);
}

SequenceTracker::Result SequenceTracker::observe(std::uint16_t seq) {
    if (!last_) {
        last_ = seq;
        return {Verdict::First};
    }
    const auto ahead = static_cast<std::uint16_t>(seq - *last_);
    if (ahead == 0 || ahead > 0x10000 - 1 - kOldWindow) {
        return {Verdict::Old};
    }
    last_ = seq;
    if (ahead == 1) {
        return {Verdict::Next};
    }
    if (ahead <= kMaxGap) {
        return {Verdict::Gap, static_cast<std::uint32_t>(ahead - 1)};
    }
    return {Verdict::Restart};
}

PayloadWriter& PayloadWriter::u8(std::uint8_t v) {
    bytes_.push_back(v);
    return *this;
}

PayloadWriter& PayloadWriter::u16(std::uint16_t v) {
    bytes_.push_back(static_cast<std::uint8_t>(v & 0xFF));
    bytes_.push_back(static_cast<std::uint8_t>(v >> 8));
    return *this;
}

PayloadWriter& PayloadWriter::u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) {
        bytes_.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
    }
    return *this;
}

PayloadWriter& PayloadWriter::text(std::string_view s, std::size_t width) {
    for (std::size_t i = 0; i < width; ++i) {
        const char c = i < s.size() ? s[i] : ' ';
        // The LCD takes printable ASCII; anything else would be a glyph of the controller's ROM.
        bytes_.push_back(c >= 0x20 && c < 0x7F ? static_cast<std::uint8_t>(c) : static_cast<std::uint8_t>('?'));
    }
    return *this;
}

std::uint8_t PayloadReader::u8() {
    if (at_ + 1 > bytes_.size()) {
        ok_ = false;
        return 0;
    }
    return bytes_[at_++];
}

std::uint16_t PayloadReader::u16() {
    const std::uint16_t lo = u8();
    const std::uint16_t hi = u8();
    return static_cast<std::uint16_t>(lo | (hi << 8));
}

std::uint32_t PayloadReader::u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
        v |= static_cast<std::uint32_t>(u8()) << (8 * i);
    }
    return v;
}

std::string PayloadReader::text(std::size_t width) {
    std::string s;
    for (std::size_t i = 0; i < width; ++i) {
        s.push_back(static_cast<char>(u8()));
    }
    return s;
}

}  // namespace tritonz::serial
