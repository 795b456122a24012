#pragma once
// The DHT11's answer, decoded from the kernel-timestamped edges of its data line (see
// hardware/gpio.hpp for the exchange). After the host's start pulse the sensor pulls low 80 us,
// high 80 us, then sends 40 bits, each a ~50 us low followed by a high of 26-28 us (0) or
// ~70 us (1): humidity integer and decimal, temperature integer and decimal, and a checksum,
// the low byte of the sum of the other four.

#include <cstdint>
#include <string>
#include <vector>

#include "tritonz/hardware/gpio.hpp"

namespace tritonz::sensing {

struct Dht11Reading {
    enum class Error { None, Timeout, MissingEdges, Checksum, OutOfRange };
    Error error = Error::None;
    double humidity_pct = 0;
    double temperature_c = 0;
    std::string detail;  // what went wrong, for the log
    bool ok() const { return error == Error::None; }
};

Dht11Reading decode_dht11(const std::vector<hardware::Edge>& edges);

// The edges a healthy DHT11 sends for these five bytes, starting at t0 (for tests and the fake).
std::vector<hardware::Edge> dht11_edges(const std::uint8_t bytes[5], std::int64_t t0_ns = 0);

}  // namespace tritonz::sensing
