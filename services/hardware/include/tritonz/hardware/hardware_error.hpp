#pragma once
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace tritonz::hardware {

// A device that cannot be opened, configured or written: the message names the device and why.
class HardwareError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// "0x40": how device addresses are written in datasheets and i2cdetect.
inline std::string hex_byte(std::uint8_t v) {
    char buf[8];
    std::snprintf(buf, sizeof(buf), "0x%02x", v);
    return buf;
}

}  // namespace tritonz::hardware
