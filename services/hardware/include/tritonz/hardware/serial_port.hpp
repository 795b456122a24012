#pragma once
// A serial device in raw mode (USB-serial of the radio's ESP8266 or the I/O board, a UART, or a
// pseudo-terminal standing in for either), and the pseudo-terminal the emulators offer.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "tritonz/hardware/hardware_error.hpp"

namespace tritonz::hardware {

// Thrown when a port that was open is gone (USB unplugged, the pty's other side closed).
class DeviceGone : public HardwareError {
public:
    using HardwareError::HardwareError;
};

class SerialPort {
public:
    // Opens `path` raw, 8N1, no flow control, at `baud` (ignored by a pty). Throws HardwareError
    // naming the path and the reason.
    SerialPort(std::string path, int baud);
    ~SerialPort();
    SerialPort(const SerialPort&) = delete;
    SerialPort& operator=(const SerialPort&) = delete;

    // Bytes waiting, up to buf.size(), after waiting at most `timeout` for the first. 0 when none
    // came. Throws DeviceGone when the device went away.
    std::size_t read_some(std::span<std::uint8_t> buf, std::chrono::milliseconds timeout);
    // The whole of `bytes` in one write() where the kernel takes it (a frame is never split by
    // another writer's). Throws DeviceGone.
    void write_all(std::span<const std::uint8_t> bytes);
    const std::string& path() const { return path_; }
    int fd() const { return fd_; }

private:
    std::string path_;
    int fd_ = -1;
};

// The master side of a pseudo-terminal, with a symlink at `link` to its slave (/dev/pts/N) so
// the service under test opens a fixed path as if it were /dev/ttyUSB0. The slave is raw.
class PseudoTerminal {
public:
    explicit PseudoTerminal(std::string link);
    ~PseudoTerminal();  // closes the master (the other side sees a hang-up) and removes the link
    PseudoTerminal(const PseudoTerminal&) = delete;
    PseudoTerminal& operator=(const PseudoTerminal&) = delete;

    // As SerialPort's; a master whose slave is not open reads nothing (no error).
    std::size_t read_some(std::span<std::uint8_t> buf, std::chrono::milliseconds timeout);
    void write_all(std::span<const std::uint8_t> bytes);
    const std::string& slave_path() const { return slave_; }
    int fd() const { return master_; }  // to poll() several at once
    const std::string& link() const { return link_; }

private:
    std::string link_;
    std::string slave_;
    int master_ = -1;
    int keep_slave_ = -1;  // held open so the master never reads EIO before the service opens it
};

}  // namespace tritonz::hardware
