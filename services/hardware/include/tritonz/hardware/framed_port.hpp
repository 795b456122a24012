#pragma once
// A serial link that speaks TritonZ frames and survives its device coming and going: the radio
// bridge's or the I/O board's USB-serial may be unplugged at sea. When the device goes away it
// says so once, keeps the process running, and reopens the same path every `retry` until the
// device is back.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "tritonz/common/serial_frame.hpp"
#include "tritonz/hardware/serial_port.hpp"

namespace tritonz::hardware {

class FramedPort {
public:
    enum class Event { Opened, Lost };
    using OnFrame = std::function<void(const serial::Frame&)>;
    using OnEvent = std::function<void(Event, const std::string& detail)>;

    FramedPort(std::string path, int baud, std::chrono::milliseconds retry = std::chrono::milliseconds(500));
    ~FramedPort();

    // Opens the port when it is closed and the retry time has come, then waits up to `timeout`
    // for bytes and hands out every whole frame. Never throws for a missing or vanished device.
    void poll(std::chrono::milliseconds timeout, const OnFrame& on_frame, const OnEvent& on_event);
    // Frames and sends with the port's own sequence counter; false when the port is not open or
    // the write failed (the next poll notices a vanished device).
    bool send(std::uint8_t type, std::vector<std::uint8_t> payload);
    bool is_open() const { return port_ != nullptr; }
    // Since construction: a reopen keeps counting.
    const serial::DecodeStats& stats() const { return decoder_.stats(); }
    const std::string& path() const { return path_; }

private:
    void close(const std::string& why, const OnEvent& on_event);

    std::string path_;
    int baud_;
    std::chrono::milliseconds retry_;
    std::unique_ptr<SerialPort> port_;
    std::chrono::steady_clock::time_point next_try_{};
    bool reported_missing_ = false;
    serial::FrameDecoder decoder_;
    std::uint16_t seq_ = 0;
};

}  // namespace tritonz::hardware
