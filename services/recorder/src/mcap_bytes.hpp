#pragma once
// Little-endian fields as the MCAP specification lays them out; private to the writer and reader.

#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "tritonz/recording/mcap.hpp"

namespace tritonz::recording::detail {

class Out {
public:
    void u8(std::uint8_t v) { bytes.push_back(v); }
    void u16(std::uint16_t v) { le(v, 2); }
    void u32(std::uint32_t v) { le(v, 4); }
    void u64(std::uint64_t v) { le(v, 8); }
    void raw(std::span<const std::uint8_t> b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
    void str(const std::string& s) {
        u32(static_cast<std::uint32_t>(s.size()));
        bytes.insert(bytes.end(), s.begin(), s.end());
    }
    void string_map(const std::map<std::string, std::string>& m) {
        Out inner;
        for (const auto& [k, v] : m) {
            inner.str(k);
            inner.str(v);
        }
        u32(static_cast<std::uint32_t>(inner.bytes.size()));
        raw(inner.bytes);
    }
    void count_map(const std::map<std::uint16_t, std::uint64_t>& m) {
        u32(static_cast<std::uint32_t>(m.size() * 10));
        for (const auto& [k, v] : m) {
            u16(k);
            u64(v);
        }
    }
    std::vector<std::uint8_t> bytes;

private:
    void le(std::uint64_t v, int n) {
        for (int i = 0; i < n; ++i) {
            bytes.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
        }
    }
};

// One record: opcode, u64 length, content.
inline std::vector<std::uint8_t> record(Opcode op, const Out& content) {
    Out r;
    r.u8(static_cast<std::uint8_t>(op));
    r.u64(content.bytes.size());
    r.raw(content.bytes);
    return std::move(r.bytes);
}

// Reads fields from a record's content; every read past its end throws, naming the record and
// the file offset it started at.
class In {
public:
    In(std::span<const std::uint8_t> bytes, std::string what, std::uint64_t offset)
        : b_(bytes), what_(std::move(what)), offset_(offset) {}
    std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
    std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
    std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
    std::uint64_t u64() { return le(8); }
    std::span<const std::uint8_t> take(std::uint64_t n) {
        need(n);
        const auto s = b_.subspan(pos_, n);
        pos_ += n;
        return s;
    }
    std::string str() {
        const auto n = u32();
        const auto s = take(n);
        return {s.begin(), s.end()};
    }
    std::map<std::string, std::string> string_map() {
        In inner(take(u32()), what_, offset_);
        std::map<std::string, std::string> m;
        while (!inner.done()) {
            auto k = inner.str();
            m[k] = inner.str();
        }
        return m;
    }
    std::map<std::uint16_t, std::uint64_t> count_map() {
        In inner(take(u32()), what_, offset_);
        std::map<std::uint16_t, std::uint64_t> m;
        while (!inner.done()) {
            const auto k = inner.u16();
            m[k] = inner.u64();
        }
        return m;
    }
    std::span<const std::uint8_t> rest() { return take(b_.size() - pos_); }
    bool done() const { return pos_ == b_.size(); }

private:
    void need(std::uint64_t n) const {
        if (n > b_.size() - pos_) {
            throw McapError(what_ + " at byte " + std::to_string(offset_) + " is shorter than its fields");
        }
    }
    std::uint64_t le(int n) {
        need(static_cast<std::uint64_t>(n));
        std::uint64_t v = 0;
        for (int i = 0; i < n; ++i) {
            v |= static_cast<std::uint64_t>(b_[pos_ + i]) << (8 * i);
        }
        pos_ += static_cast<std::size_t>(n);
        return v;
    }
    std::span<const std::uint8_t> b_;
    std::size_t pos_ = 0;
    std::string what_;
    std::uint64_t offset_;
};

}  // namespace tritonz::recording::detail
