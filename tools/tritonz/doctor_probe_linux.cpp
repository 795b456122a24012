// The doctor's questions to a Linux board's devices. Nothing is written to any device, and a
// serial port is opened and closed without a byte read (a service may be using it).
#include <fcntl.h>
#include <gpiod.h>
#include <linux/i2c-dev.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "doctor.hpp"

namespace tritonz::cli {

namespace {

ProbeResult from_errno(int e) {
    const std::string text = std::strerror(e);
    switch (e) {
        case ENOENT:
        case ENODEV:
        case ENXIO:
            return {ProbeProblem::Missing, text};
        case EACCES:
        case EPERM:
            return {ProbeProblem::NoPermission, text};
        case EBUSY:
            return {ProbeProblem::Busy, text};
        default:
            return {ProbeProblem::Other, text};
    }
}

class Fd {
public:
    explicit Fd(int fd) : fd_(fd) {}
    ~Fd() {
        if (fd_ >= 0) ::close(fd_);
    }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    int get() const { return fd_; }

private:
    int fd_;
};

class LinuxProbe final : public DeviceProbe {
public:
    ProbeResult i2c(const std::string& bus, std::uint8_t address) override {
        Fd fd(::open(bus.c_str(), O_RDWR | O_CLOEXEC));
        if (fd.get() < 0) {
            return from_errno(errno);
        }
        if (::ioctl(fd.get(), I2C_SLAVE, address) < 0) {
            const int e = errno;
            return e == EBUSY ? ProbeResult{ProbeProblem::Busy, "a kernel driver holds that address"} : from_errno(e);
        }
        std::uint8_t byte = 0;
        if (::read(fd.get(), &byte, 1) != 1) {
            return {ProbeProblem::NoAnswer, std::strerror(errno)};
        }
        return {};
    }

    ProbeResult gpio_line(const std::string& chip_name, unsigned offset) override {
        errno = 0;
        gpiod_chip* chip = gpiod_chip_open_lookup(chip_name.c_str());
        if (!chip) {
            return from_errno(errno ? errno : ENOENT);
        }
        ProbeResult r;
        const unsigned lines = gpiod_chip_num_lines(chip);
        if (offset >= lines) {
            r = {ProbeProblem::NoSuchLine, fmt::format("{} has {} lines (0 to {})", chip_name, lines, lines - 1)};
        } else if (gpiod_line* line = gpiod_chip_get_line(chip, offset); !line) {
            r = from_errno(errno);
        } else if (gpiod_line_is_used(line)) {
            const char* consumer = gpiod_line_consumer(line);
            r = {ProbeProblem::Busy, consumer ? consumer : "the kernel"};
        }
        gpiod_chip_close(chip);
        return r;
    }

    ProbeResult serial(const std::string& path) override {
        Fd fd(::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
        if (fd.get() < 0) {
            return from_errno(errno);
        }
        termios t{};
        if (::tcgetattr(fd.get(), &t) != 0) {
            return {ProbeProblem::WrongKind, std::strerror(errno)};
        }
        return {};
    }

    ProbeResult pwm_chip(const std::string& chip, int channel) override {
        if (!std::filesystem::exists(chip)) {
            return {ProbeProblem::Missing, ""};
        }
        if (channel < 0) {
            return {};
        }
        int npwm = -1;
        std::ifstream(chip + "/npwm") >> npwm;
        if (npwm >= 0 && channel >= npwm) {
            return {ProbeProblem::NoSuchLine, fmt::format("{} has {} channels", chip, npwm)};
        }
        return {};
    }

    ProbeResult camera(const std::string& device) override {
        Fd fd(::open(device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC));
        if (fd.get() < 0) {
            return from_errno(errno);
        }
        v4l2_capability cap{};
        if (::ioctl(fd.get(), VIDIOC_QUERYCAP, &cap) < 0) {
            return {ProbeProblem::WrongKind, "not a V4L2 device"};
        }
        const auto caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
        const std::string name = fmt::format("{}, driver {}", reinterpret_cast<const char*>(cap.card),
                                             reinterpret_cast<const char*>(cap.driver));
        if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) {
            return {ProbeProblem::WrongKind, name + ": cannot capture (a codec or metadata node: try the next /dev/video)"};
        }
        return {ProbeProblem::None, name};
    }

    ProbeResult file(const std::string& path) override {
        return std::filesystem::exists(path) ? ProbeResult{} : ProbeResult{ProbeProblem::Missing, ""};
    }
};

}  // namespace

std::unique_ptr<DeviceProbe> linux_probe() { return std::make_unique<LinuxProbe>(); }

}  // namespace tritonz::cli
