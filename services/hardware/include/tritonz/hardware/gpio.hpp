#pragma once
// GPIO lines through the kernel's character device (libgpiod 1.6, Debian 12): a debounced-by-
// the-caller input (the leak probe), and the DHT11's one-wire exchange, where the host pulls
// the line low to ask and the sensor answers with 40 bits as pulse widths. The edges are
// timestamped by the kernel, so a busy Pi loses no bit to scheduling; decoding them is pure
// logic, elsewhere (sensing's Dht11Decoder).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

struct gpiod_chip;
struct gpiod_line;

namespace tritonz::hardware {

struct Edge {
    std::int64_t t_ns;  // kernel timestamp
    bool rising;
};

class GpioChip {
public:
    // "gpiochip0", "/dev/gpiochip0" or a label. Throws HardwareError naming it when absent.
    explicit GpioChip(const std::string& name);
    ~GpioChip();
    GpioChip(const GpioChip&) = delete;
    GpioChip& operator=(const GpioChip&) = delete;
    gpiod_line* line(unsigned offset) const;  // throws HardwareError when the chip has no such line
    const std::string& name() const { return name_; }

private:
    std::string name_;
    gpiod_chip* chip_ = nullptr;
};

class GpioInput {
public:
    GpioInput(const GpioChip& chip, unsigned offset, bool active_low, const std::string& consumer);
    ~GpioInput();
    GpioInput(const GpioInput&) = delete;
    GpioInput& operator=(const GpioInput&) = delete;
    bool read() const;  // active level: true. Throws HardwareError.

private:
    gpiod_line* line_;
    std::string where_;
};

class Dht11Line {
public:
    Dht11Line(const GpioChip& chip, unsigned offset, std::string consumer);
    ~Dht11Line();
    Dht11Line(const Dht11Line&) = delete;
    Dht11Line& operator=(const Dht11Line&) = delete;
    // Pulls the line low for 20 ms, releases it, and returns the edges that follow until the
    // line has been quiet for 2 ms (or 10 ms have passed). Throws HardwareError when the line
    // cannot be driven or watched.
    std::vector<Edge> exchange();

private:
    gpiod_line* line_;
    std::string consumer_;
    std::string where_;
};

}  // namespace tritonz::hardware
