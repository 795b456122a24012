#include "tritonz/hardware/framed_port.hpp"

#include <array>
#include <thread>

namespace tritonz::hardware {

FramedPort::FramedPort(std::string path, int baud, std::chrono::milliseconds retry)
    : path_(std::move(path)), baud_(baud), retry_(retry) {}

FramedPort::~FramedPort() = default;

void FramedPort::close(const std::string& why, const OnEvent& on_event) {
    port_.reset();
    decoder_.drop_partial();  // a half frame from before the loss is not to be finished
    next_try_ = std::chrono::steady_clock::now() + retry_;
    reported_missing_ = true;
    on_event(Event::Lost, why);
}

void FramedPort::poll(std::chrono::milliseconds timeout, const OnFrame& on_frame, const OnEvent& on_event) {
    if (!port_) {
        const auto now = std::chrono::steady_clock::now();
        if (now < next_try_) {
            std::this_thread::sleep_for(std::min(timeout, std::chrono::duration_cast<std::chrono::milliseconds>(next_try_ - now)));
            return;
        }
        try {
            port_ = std::make_unique<SerialPort>(path_, baud_);
            reported_missing_ = false;
            on_event(Event::Opened, path_);
        } catch (const HardwareError& e) {
            next_try_ = now + retry_;
            if (!reported_missing_) {
                reported_missing_ = true;
                on_event(Event::Lost, e.what());
            }
            std::this_thread::sleep_for(std::min(timeout, retry_));
            return;
        }
    }
    std::array<std::uint8_t, 512> buf;
    try {
        const std::size_t n = port_->read_some(buf, timeout);
        if (n > 0) {
            decoder_.feed(std::span(buf).first(n), on_frame);
        }
    } catch (const DeviceGone& e) {
        close(e.what(), on_event);
    }
}

bool FramedPort::send(std::uint8_t type, std::vector<std::uint8_t> payload) {
    if (!port_) {
        return false;
    }
    const auto bytes = serial::encode_frame(serial::Frame{type, ++seq_, std::move(payload)});
    try {
        port_->write_all(bytes);
        return true;
    } catch (const HardwareError&) {
        return false;
    }
}

}  // namespace tritonz::hardware
