#include "tritonz/hardware/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace tritonz::hardware {

namespace {

std::string errno_text() { return std::strerror(errno); }

speed_t speed_for(int baud) {
    switch (baud) {
        case 9600: return B9600;
        case 19200: return B19200;
        case 38400: return B38400;
        case 57600: return B57600;
        case 115200: return B115200;
        case 230400: return B230400;
        case 460800: return B460800;
        case 921600: return B921600;
        default: break;
    }
    throw HardwareError("unsupported serial speed " + std::to_string(baud) +
                        " (9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600)");
}

void make_raw(int fd, speed_t speed, const std::string& what) {
    termios t{};
    if (tcgetattr(fd, &t) != 0) {
        throw HardwareError(what + ": not a terminal: " + errno_text());
    }
    cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    cfsetispeed(&t, speed);
    cfsetospeed(&t, speed);
    if (tcsetattr(fd, TCSANOW, &t) != 0) {
        throw HardwareError(what + ": cannot set raw mode: " + errno_text());
    }
}

// Waits for input, then reads what is there. `gone_on_hup`: for the slave side, a hang-up is the
// device going away; a pty master sees POLLHUP whenever no slave is open, which is not an error.
std::size_t poll_read(int fd, std::span<std::uint8_t> buf, std::chrono::milliseconds timeout, const std::string& path,
                      bool gone_on_hup) {
    pollfd p{fd, POLLIN, 0};
    const int n = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (n < 0) {
        if (errno == EINTR) {
            return 0;
        }
        throw DeviceGone(path + ": poll failed: " + errno_text());
    }
    if (n == 0) {
        return 0;
    }
    if ((p.revents & (POLLERR | POLLNVAL)) != 0 || ((p.revents & POLLHUP) != 0 && gone_on_hup && (p.revents & POLLIN) == 0)) {
        throw DeviceGone(path + ": device hung up");
    }
    if ((p.revents & POLLIN) == 0) {
        if (!gone_on_hup) {
            ::usleep(static_cast<useconds_t>(std::min<long>(timeout.count(), 20) * 1000));
        }
        return 0;
    }
    const ssize_t got = ::read(fd, buf.data(), buf.size());
    if (got < 0) {
        if (errno == EAGAIN || errno == EINTR || (errno == EIO && !gone_on_hup)) {
            return 0;
        }
        throw DeviceGone(path + ": read failed: " + errno_text());
    }
    if (got == 0 && gone_on_hup) {
        throw DeviceGone(path + ": end of file");
    }
    return static_cast<std::size_t>(got);
}

void write_fd(int fd, std::span<const std::uint8_t> bytes, const std::string& path) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            if (errno == EAGAIN) {
                // The other side is not draining: the frame is late anyway, the next one repairs it.
                throw HardwareError(path + ": output full, frame dropped");
            }
            throw DeviceGone(path + ": write failed: " + errno_text());
        }
        done += static_cast<std::size_t>(n);
    }
}

}  // namespace

SerialPort::SerialPort(std::string path, int baud) : path_(std::move(path)) {
    const speed_t speed = speed_for(baud);
    fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
        throw HardwareError("cannot open serial port " + path_ + ": " + errno_text());
    }
    try {
        make_raw(fd_, speed, path_);
    } catch (...) {
        ::close(fd_);
        throw;
    }
    tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

std::size_t SerialPort::read_some(std::span<std::uint8_t> buf, std::chrono::milliseconds timeout) {
    return poll_read(fd_, buf, timeout, path_, true);
}

void SerialPort::write_all(std::span<const std::uint8_t> bytes) { write_fd(fd_, bytes, path_); }

PseudoTerminal::PseudoTerminal(std::string link) : link_(std::move(link)) {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
        throw HardwareError("cannot create a pseudo-terminal: " + errno_text());
    }
    char name[128];
    if (::ptsname_r(master_, name, sizeof(name)) != 0) {
        ::close(master_);
        throw HardwareError("cannot name the pseudo-terminal: " + errno_text());
    }
    slave_ = name;
    keep_slave_ = ::open(slave_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (keep_slave_ >= 0) {
        make_raw(keep_slave_, B115200, slave_);
    }
    std::error_code ec;
    std::filesystem::remove(link_, ec);
    std::filesystem::create_symlink(slave_, link_, ec);
    if (ec) {
        ::close(master_);
        if (keep_slave_ >= 0) {
            ::close(keep_slave_);
        }
        throw HardwareError("cannot link " + link_ + " to " + slave_ + ": " + ec.message());
    }
}

PseudoTerminal::~PseudoTerminal() {
    std::error_code ec;
    std::filesystem::remove(link_, ec);
    if (keep_slave_ >= 0) {
        ::close(keep_slave_);
    }
    ::close(master_);
}

std::size_t PseudoTerminal::read_some(std::span<std::uint8_t> buf, std::chrono::milliseconds timeout) {
    return poll_read(master_, buf, timeout, slave_, false);
}

void PseudoTerminal::write_all(std::span<const std::uint8_t> bytes) { write_fd(master_, bytes, slave_); }

}  // namespace tritonz::hardware
