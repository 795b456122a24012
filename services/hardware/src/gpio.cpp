#include "tritonz/hardware/gpio.hpp"

#include <gpiod.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include "tritonz/hardware/hardware_error.hpp"

namespace tritonz::hardware {

namespace {
std::string errno_text() { return std::strerror(errno); }
}  // namespace

GpioChip::GpioChip(const std::string& name) : name_(name) {
    chip_ = ::gpiod_chip_open_lookup(name.c_str());
    if (chip_ == nullptr) {
        throw HardwareError("GPIO chip " + name + " not found: " + errno_text() + " (see gpiodetect)");
    }
}

GpioChip::~GpioChip() {
    if (chip_ != nullptr) {
        ::gpiod_chip_close(chip_);
    }
}

gpiod_line* GpioChip::line(unsigned offset) const {
    gpiod_line* l = ::gpiod_chip_get_line(chip_, offset);
    if (l == nullptr) {
        throw HardwareError("GPIO chip " + name_ + " has no line " + std::to_string(offset) + " (see gpioinfo)");
    }
    return l;
}

GpioInput::GpioInput(const GpioChip& chip, unsigned offset, bool active_low, const std::string& consumer)
    : line_(chip.line(offset)), where_(chip.name() + " line " + std::to_string(offset)) {
    const int flags = active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
    if (::gpiod_line_request_input_flags(line_, consumer.c_str(), flags) < 0) {
        throw HardwareError("cannot request " + where_ + " as input: " + errno_text() + " (in use?)");
    }
}

GpioInput::~GpioInput() { ::gpiod_line_release(line_); }

bool GpioInput::read() const {
    const int v = ::gpiod_line_get_value(line_);
    if (v < 0) {
        throw HardwareError("cannot read " + where_ + ": " + errno_text());
    }
    return v == 1;
}

Dht11Line::Dht11Line(const GpioChip& chip, unsigned offset, std::string consumer)
    : line_(chip.line(offset)), consumer_(std::move(consumer)), where_(chip.name() + " line " + std::to_string(offset)) {
    // Idle high (the DHT11's data line has a pull-up); checked here so a wrong line fails at start.
    if (::gpiod_line_request_input(line_, consumer_.c_str()) < 0) {
        throw HardwareError("cannot request " + where_ + " for the DHT11: " + errno_text() + " (in use?)");
    }
    ::gpiod_line_release(line_);
}

Dht11Line::~Dht11Line() = default;

std::vector<Edge> Dht11Line::exchange() {
    if (::gpiod_line_request_output(line_, consumer_.c_str(), 0) < 0) {
        throw HardwareError("cannot drive " + where_ + " low for the DHT11 start pulse: " + errno_text());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // datasheet: at least 18 ms
    ::gpiod_line_release(line_);
    if (::gpiod_line_request_both_edges_events_flags(line_, consumer_.c_str(), GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP) < 0 &&
        ::gpiod_line_request_both_edges_events(line_, consumer_.c_str()) < 0) {
        throw HardwareError("cannot watch " + where_ + " for the DHT11's answer: " + errno_text());
    }
    std::vector<Edge> edges;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(10);
    while (std::chrono::steady_clock::now() < deadline && edges.size() < 100) {
        const timespec quiet{0, 2'000'000};
        const int ready = ::gpiod_line_event_wait(line_, &quiet);
        if (ready <= 0) {
            break;  // quiet for 2 ms: the frame is over (or never came)
        }
        gpiod_line_event ev{};
        if (::gpiod_line_event_read(line_, &ev) < 0) {
            break;
        }
        edges.push_back(Edge{static_cast<std::int64_t>(ev.ts.tv_sec) * 1'000'000'000 + ev.ts.tv_nsec,
                             ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE});
    }
    ::gpiod_line_release(line_);
    return edges;
}

}  // namespace tritonz::hardware
