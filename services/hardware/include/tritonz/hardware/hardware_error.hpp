#pragma once
#include <stdexcept>

namespace tritonz::hardware {

// A device that cannot be opened, configured or written: the message names the device and why.
class HardwareError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace tritonz::hardware
