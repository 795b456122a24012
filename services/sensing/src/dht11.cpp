#include "tritonz/sensing/dht11.hpp"

#include <fmt/format.h>

namespace tritonz::sensing {

namespace {
constexpr std::int64_t kUs = 1000;
constexpr std::int64_t kOneThreshold = 48 * kUs;  // between a 0's 28 us and a 1's 70 us high
constexpr std::int64_t kMaxHigh = 100 * kUs;      // longer: not a DHT11 bit
}  // namespace

Dht11Reading decode_dht11(const std::vector<hardware::Edge>& edges) {
    Dht11Reading r;
    if (edges.size() < 4) {
        r.error = Dht11Reading::Error::Timeout;
        r.detail = fmt::format("no answer ({} edges)", edges.size());
        return r;
    }
    // Every high pulse (a rising edge, then the falling edge after it) that follows the sensor's
    // first pull-down; the last 40 are the bits, whatever preceded them (the host's release and
    // the 80 us response may or may not be seen, depending on when watching began).
    std::vector<std::int64_t> highs;
    bool seen_low = false;
    for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
        if (!edges[i].rising) {
            seen_low = true;
            continue;
        }
        if (seen_low && !edges[i + 1].rising) {
            highs.push_back(edges[i + 1].t_ns - edges[i].t_ns);
        }
    }
    if (highs.size() < 40) {
        r.error = Dht11Reading::Error::MissingEdges;
        r.detail = fmt::format("{} of 40 bits", highs.size());
        return r;
    }
    std::uint8_t bytes[5] = {};
    const std::size_t first = highs.size() - 40;
    for (std::size_t b = 0; b < 40; ++b) {
        const std::int64_t h = highs[first + b];
        if (h <= 0 || h > kMaxHigh) {
            r.error = Dht11Reading::Error::MissingEdges;
            r.detail = fmt::format("bit {} is a {} us pulse", b, h / kUs);
            return r;
        }
        bytes[b / 8] = static_cast<std::uint8_t>((bytes[b / 8] << 1) | (h > kOneThreshold ? 1 : 0));
    }
    const auto sum = static_cast<std::uint8_t>(bytes[0] + bytes[1] + bytes[2] + bytes[3]);
    if (sum != bytes[4]) {
        r.error = Dht11Reading::Error::Checksum;
        r.detail = fmt::format("checksum {:#04x}, bytes add up to {:#04x}", bytes[4], sum);
        return r;
    }
    r.humidity_pct = bytes[0] + bytes[1] / 10.0;
    // Newer DHT11s send tenths of a degree, and mark below zero with the top bit of that byte.
    r.temperature_c = (bytes[2] + (bytes[3] & 0x7F) / 10.0) * ((bytes[3] & 0x80) != 0 ? -1 : 1);
    if (r.humidity_pct > 100.0 || r.temperature_c < -20.0 || r.temperature_c > 60.0) {
        r.error = Dht11Reading::Error::OutOfRange;
        r.detail = fmt::format("{:.1f} % RH, {:.1f} C is outside what a DHT11 measures", r.humidity_pct, r.temperature_c);
    }
    return r;
}

std::vector<hardware::Edge> dht11_edges(const std::uint8_t bytes[5], std::int64_t t0_ns) {
    std::vector<hardware::Edge> e;
    std::int64_t t = t0_ns;
    e.push_back({t, false});  // response: low 80 us
    t += 80 * kUs;
    e.push_back({t, true});   // high 80 us
    t += 80 * kUs;
    for (int b = 0; b < 40; ++b) {
        e.push_back({t, false});
        t += 50 * kUs;
        e.push_back({t, true});
        t += ((bytes[b / 8] >> (7 - b % 8)) & 1) != 0 ? 70 * kUs : 27 * kUs;
    }
    e.push_back({t, false});  // end of frame: low 50 us, then released
    t += 50 * kUs;
    e.push_back({t, true});
    return e;
}

}  // namespace tritonz::sensing
