#pragma once
// `tritonz doctor`: before a first dive on real hardware, each device the configs name (I2C bus
// and address, GPIO chip and line, serial port, PWM chip, camera), the clock, the data-space
// settings and the keys, one line each with what to do about a problem. The devices are asked
// through a DeviceProbe (the Linux one, or a fake in tests); the configs are read by the services'
// own loaders, so the doctor looks where the services will.

#include <ctime>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tritonz/runtime/participant.hpp"

namespace tritonz::cli {

enum class ProbeProblem { None, Missing, NoPermission, NoAnswer, Busy, NoSuchLine, WrongKind, Other };

struct ProbeResult {
    ProbeProblem problem = ProbeProblem::None;
    std::string detail;  // the system's words (errno text, a consumer's name, a line count)
    bool ok() const { return problem == ProbeProblem::None; }
};

class DeviceProbe {
public:
    virtual ~DeviceProbe() = default;
    // A byte read from `address` on `bus` (/dev/i2c-1) is acknowledged.
    virtual ProbeResult i2c(const std::string& bus, std::uint8_t address) = 0;
    // `chip` (gpiochip0) has `line`, and it is free (Busy names who holds it).
    virtual ProbeResult gpio_line(const std::string& chip, unsigned line) = 0;
    // A serial device that opens (not read: a service may be using it).
    virtual ProbeResult serial(const std::string& path) = 0;
    // /sys/class/pwm/pwmchipN with at least channel + 1 channels.
    virtual ProbeResult pwm_chip(const std::string& chip, int channel) = 0;
    // A V4L2 device that can capture.
    virtual ProbeResult camera(const std::string& device) = 0;
    virtual ProbeResult file(const std::string& path) = 0;
};

// The one a Pi gets: i2c-dev, libgpiod, termios, sysfs, V4L2.
std::unique_ptr<DeviceProbe> linux_probe();

enum class Verdict { Ok, Note, Warn, Fail };

struct Finding {
    Verdict verdict;
    std::string subject;  // "propulsion", "clock", "keys"
    std::string text;     // what was checked and what was found, then what to do
};

struct ClockState {
    bool synchronised = false;  // the kernel's NTP state (adjtimex): a daemon keeps it in step
    std::time_t now = 0;
};

struct DoctorInput {
    std::string config_dir;  // propulsion.yaml, manipulation.yaml, sensing.yaml, video.yaml, gateway.yaml
    DdsOptions dds;          // in force for this host (the file, the environment, options)
    ClockState clock;
};

// Every finding, in the order printed: the services' devices, then clock, data space, keys.
std::vector<Finding> run_doctor(const DoctorInput& input, DeviceProbe& probe);

// "ok    propulsion  ..." / "FAIL  ..." lines; the exit status is 1 when any is Fail.
std::string render_findings(const std::vector<Finding>& findings);
bool any_failed(const std::vector<Finding>& findings);

}  // namespace tritonz::cli
