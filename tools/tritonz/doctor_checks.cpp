#include <fmt/format.h>

#include <filesystem>

#include "doctor.hpp"
#include "tritonz/common/config.hpp"
#include "tritonz/hardware/bno055.hpp"
#include "tritonz/hardware/ms5837.hpp"
#include "tritonz/manipulation/servo_output.hpp"
#include "tritonz/propulsion/pwm_output.hpp"
#include "tritonz/runtime/security.hpp"
#include "tritonz/sensing/navigation_backend.hpp"
#include "tritonz/sensing/sensor_backend.hpp"

namespace tritonz::cli {

namespace {

namespace fs = std::filesystem;

std::string hex(std::uint8_t a) { return fmt::format("0x{:02x}", a); }

// "/dev/i2c-1" -> "1", for i2cdetect's argument.
std::string bus_number(const std::string& bus) {
    const auto dash = bus.rfind('-');
    return dash == std::string::npos ? bus : bus.substr(dash + 1);
}

class Doctor {
public:
    Doctor(DeviceProbe& probe, std::vector<Finding>& out) : probe_(probe), out_(out) {}

    void add(Verdict v, const std::string& subject, std::string text) { out_.push_back({v, subject, std::move(text)}); }

    void i2c(const std::string& s, const std::string& chip, const std::string& bus, std::uint8_t address) {
        const auto what = fmt::format("{} at {} on {}", chip, hex(address), bus);
        const auto r = probe_.i2c(bus, address);
        switch (r.problem) {
            case ProbeProblem::None:
                return add(Verdict::Ok, s, what + ": answers");
            case ProbeProblem::Missing:
                return add(Verdict::Fail, s,
                           fmt::format("{}: no {}: enable I2C (Raspberry Pi OS: sudo raspi-config nonint do_i2c 0; Debian: "
                                       "dtparam=i2c_arm=on in /boot/firmware/config.txt and the i2c-dev module), then reboot",
                                       what, bus));
            case ProbeProblem::NoPermission:
                return add(Verdict::Fail, s,
                           fmt::format("{}: {} ({}): run as root or in group i2c (sudo usermod -aG i2c $USER; the "
                                       "services' user is in it)",
                                       what, bus, r.detail));
            case ProbeProblem::NoAnswer:
                return add(Verdict::Fail, s,
                           fmt::format("{}: nothing answers at {}: check its power, SDA/SCL wiring and address jumpers; "
                                       "`i2cdetect -y {}` lists what answers",
                                       what, hex(address), bus_number(bus)));
            default:
                return add(Verdict::Fail, s, fmt::format("{}: {}", what, r.detail));
        }
    }

    void gpio(const std::string& s, const std::string& use, const std::string& chip, unsigned line) {
        const auto what = fmt::format("{} on {} line {}", use, chip, line);
        const auto r = probe_.gpio_line(chip, line);
        switch (r.problem) {
            case ProbeProblem::None:
                return add(Verdict::Ok, s, what + ": free");
            case ProbeProblem::Busy:
                // Held by the service itself is how it should be while it runs.
                if (r.detail.rfind("tritonz-", 0) == 0) {
                    return add(Verdict::Ok, s, fmt::format("{}: held by {} (running)", what, r.detail));
                }
                return add(Verdict::Fail, s,
                           fmt::format("{}: in use by '{}': free it (another program or an overlay has it), or choose "
                                       "another line in sensing.yaml",
                                       what, r.detail));
            case ProbeProblem::Missing:
                return add(Verdict::Fail, s,
                           fmt::format("{}: no {}: `gpiodetect` lists this board's chips (a Pi 3 or 4's header is "
                                       "gpiochip0; a Pi 5 may call it gpiochip4)",
                                       what, chip));
            case ProbeProblem::NoSuchLine:
                return add(Verdict::Fail, s, fmt::format("{}: {}: `gpioinfo {}` lists its lines", what, r.detail, chip));
            case ProbeProblem::NoPermission:
                return add(Verdict::Fail, s,
                           fmt::format("{}: {} ({}): run as root or in group gpio (sudo usermod -aG gpio $USER)", what,
                                       chip, r.detail));
            default:
                return add(Verdict::Fail, s, fmt::format("{}: {}", what, r.detail));
        }
    }

    // `optional`: a device the service runs degraded without (the gateway's radio).
    void serial(const std::string& s, const std::string& use, const std::string& path, bool optional = false) {
        const auto what = fmt::format("{} on {}", use, path);
        const auto r = probe_.serial(path);
        switch (r.problem) {
            case ProbeProblem::None:
                return add(Verdict::Ok, s, what + ": opens");
            case ProbeProblem::Busy:
                return add(Verdict::Warn, s, fmt::format("{}: held exclusively ({}): another program has it open", what, r.detail));
            case ProbeProblem::Missing:
                return add(optional ? Verdict::Warn : Verdict::Fail, s,
                           fmt::format("{}: not there{}: plug it in; `ls -l /dev/serial/by-id/` names what is plugged "
                                       "(a stable path to put in the config)",
                                       what, optional ? " (the service runs degraded without it)" : ""));
            case ProbeProblem::NoPermission:
                return add(Verdict::Fail, s,
                           fmt::format("{}: {}: run as root or in group dialout (sudo usermod -aG dialout $USER)", what,
                                       r.detail));
            case ProbeProblem::WrongKind:
                return add(Verdict::Fail, s, fmt::format("{}: not a serial device ({})", what, r.detail));
            default:
                return add(Verdict::Fail, s, fmt::format("{}: {}", what, r.detail));
        }
    }

    void pwm(const std::string& s, const std::string& chip, int channel) {
        const auto what = channel < 0 ? chip : fmt::format("{} channel {}", chip, channel);
        const auto r = probe_.pwm_chip(chip, channel);
        if (r.ok()) {
            return add(Verdict::Ok, s, what + ": there");
        }
        if (r.problem == ProbeProblem::Missing) {
            return add(Verdict::Fail, s,
                       fmt::format("{}: not there: enable the PWM overlay (dtoverlay=pwm-2chan in /boot/firmware/config.txt), "
                                   "then reboot",
                                   what));
        }
        add(Verdict::Fail, s, fmt::format("{}: {}", what, r.detail));
    }

    void camera(const std::string& device) {
        const auto r = probe_.camera(device);
        if (r.ok()) {
            return add(Verdict::Ok, "video", fmt::format("camera {}: a capture device ({})", device, r.detail));
        }
        if (r.problem == ProbeProblem::Missing) {
            return add(Verdict::Fail, "video",
                       fmt::format("camera {}: not there: a USB camera, plug it in; the Pi camera on Raspberry Pi OS "
                                   "bookworm is a libcamera device: backend gstreamer with libcamerasrc in video.yaml",
                                   device));
        }
        if (r.problem == ProbeProblem::NoPermission) {
            return add(Verdict::Fail, "video",
                       fmt::format("camera {}: {}: run as root or in group video (sudo usermod -aG video $USER)", device, r.detail));
        }
        add(Verdict::Fail, "video", fmt::format("camera {}: {}", device, r.detail));
    }

private:
    DeviceProbe& probe_;
    std::vector<Finding>& out_;
};

// Each service's config, through its own loader. A config the loader refuses is a finding.
template <typename F>
void with_config(Doctor& d, const std::string& dir, const std::string& service, F&& check) {
    const auto path = (fs::path(dir) / (service + ".yaml")).string();
    if (!fs::exists(path)) {
        return d.add(Verdict::Note, service, path + ": no such file, not checked");
    }
    try {
        check(ConfigSection::load_file(path));
    } catch (const ConfigError& e) {
        d.add(Verdict::Fail, service, e.what());
    }
}

void no_device(Doctor& d, const std::string& service, const std::string& backend) {
    d.add(Verdict::Note, service, fmt::format("backend {}: no device to check", backend));
}

void check_services(Doctor& d, const std::string& dir) {
    with_config(d, dir, "propulsion", [&](const ConfigSection& c) {
        const auto o = propulsion::load_output_config(c);
        if (o.backend == "pca9685") {
            d.i2c("propulsion", "PCA9685", o.i2c_device, o.i2c_address);
        } else if (o.backend == "sysfs-pwm") {
            d.pwm("propulsion", o.pwm_chip, -1);
        } else if (o.backend == "mcu") {
            d.serial("propulsion", "the I/O board", o.mcu.device);
        } else {
            no_device(d, "propulsion", o.backend);
        }
    });
    with_config(d, dir, "manipulation", [&](const ConfigSection& c) {
        const auto o = manipulation::load_servo_config(c);
        if (o.backend == "pca9685") {
            d.i2c("manipulation", "PCA9685", o.i2c_device, o.i2c_address);
        } else if (o.backend == "sysfs-pwm") {
            d.pwm("manipulation", o.pwm_chip, o.pwm_channel);
        } else if (o.backend == "mcu") {
            d.serial("manipulation", "the I/O board", o.mcu_device);
        } else {
            no_device(d, "manipulation", o.backend);
        }
    });
    with_config(d, dir, "sensing", [&](const ConfigSection& c) {
        const auto b = sensing::load_backend_config(c);
        if (b.backend == "linux") {
            d.gpio("sensing", "DHT11", b.hw.gpio_chip, b.hw.dht11_line);
            d.gpio("sensing", "leak probe", b.hw.gpio_chip, b.hw.leak_line);
            d.i2c("sensing", "ADS1115 (battery)", b.hw.i2c_device, b.hw.adc.address);
        } else if (b.backend == "mcu") {
            d.serial("sensing", "the I/O board", b.mcu.device);
        } else {
            no_device(d, "sensing", b.backend);
        }
        const auto n = sensing::load_navigation_config(c, b.backend);
        if (n.backend == "linux") {
            d.i2c("sensing", "MS5837 (depth)", n.i2c_device, hardware::Ms5837::kAddress);
            d.i2c("sensing", "BNO055 (attitude)", n.i2c_device, n.imu_address);
        } else if (n.backend != b.backend) {
            d.add(Verdict::Note, "sensing", fmt::format("navigation backend {}: no device to check", n.backend));
        }
    });
    // Video's and the gateway's loaders live with OpenCV and the node: their two keys read here.
    with_config(d, dir, "video", [&](const ConfigSection& c) {
        const auto backend = c.choice("backend", "sim", {"sim", "v4l2", "gstreamer", "file"});
        if (backend == "v4l2") {
            d.camera(c.text("device", "/dev/video0"));
        } else if (backend == "file") {
            const auto file = c.file_path("file", "", ConfigSection::Missing::Allowed);
            const auto r = fs::exists(file) ? ProbeResult{} : ProbeResult{ProbeProblem::Missing, ""};
            d.add(r.ok() ? Verdict::Ok : Verdict::Fail, "video",
                  fmt::format("video file {}: {}", file, r.ok() ? "there" : "not there"));
        } else if (backend == "gstreamer") {
            d.add(Verdict::Note, "video",
                  "backend gstreamer: its pipeline is not checked here; `gst-launch-1.0` with it (appsink replaced by "
                  "fakesink) shows whether it runs");
        } else {
            no_device(d, "video", backend);
        }
    });
    with_config(d, dir, "gateway", [&](const ConfigSection& c) {
        d.serial("gateway", "the handheld's radio", c.section("radio").text("device", "/dev/ttyUSB0"), true);
    });
}

void check_clock(Doctor& d, const ClockState& clock) {
    char now[32];
    std::strftime(now, sizeof(now), "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&clock.now));
    if (clock.synchronised) {
        return d.add(Verdict::Ok, "clock", fmt::format("{}, synchronised (NTP)", now));
    }
    d.add(Verdict::Warn, "clock",
          fmt::format("{}, not synchronised: a Pi has no battery clock, so stamps and keys' validity go by whatever it "
                      "booted with; sync it from the topside (systemd-timesyncd with NTP=<topside> in "
                      "/etc/systemd/timesyncd.conf)",
                      now));
}

void check_data_space(Doctor& d, const DdsOptions& o) {
    const std::string profile = o.profiles_file.empty() ? "lan" : o.profiles_file;
    d.add(Verdict::Note, "dds",
          fmt::format("vehicle '{}', domain {}, profile {}, peers {}, addresses {}", o.vehicle, o.domain, profile,
                      o.peers.empty() ? "none" : fmt::format("{}", fmt::join(o.peers, ",")),
                      o.addresses.empty() ? "every interface's" : fmt::format("{}", fmt::join(o.addresses, ","))));
    if (profile == "tether" && o.peers.empty()) {
        d.add(Verdict::Fail, "dds",
              "profile tether with no peers: discovery goes only to 127.0.0.1, so the other end of the tether is never "
              "found; set TRITONZ_PEERS (the vehicle lists the topside, the topside the vehicle)");
    }
}

void check_keys(Doctor& d, const DdsOptions& o, std::time_t now) {
    if (o.keys_dir.empty()) {
        return d.add(Verdict::Note, "keys",
                     "DDS Security off (no TRITONZ_KEYS): anyone who reaches the tether can read and steer");
    }
    if (!fs::is_directory(o.keys_dir)) {
        return d.add(Verdict::Fail, "keys",
                     fmt::format("TRITONZ_KEYS={}: no such directory: make the keys with `tritonz keys --out DIR` and copy "
                                 "this host's part there",
                                 o.keys_dir));
    }
    std::vector<std::string> nodes;
    if (!o.node.empty()) {
        nodes.push_back(o.node);
    } else {
        for (const auto* n : {"vehicle", "gateway", "topside", "web"}) {
            if (fs::exists(fs::path(o.keys_dir) / n)) {
                nodes.emplace_back(n);
            }
        }
    }
    if (nodes.empty()) {
        return d.add(Verdict::Fail, "keys",
                     fmt::format("{} holds no node (vehicle, gateway, topside, web): copy this host's part of a `tritonz "
                                 "keys --out` directory there",
                                 o.keys_dir));
    }
    for (const auto& n : nodes) {
        try {
            const std::time_t until = check_security(o.keys_dir, n);
            const double days = std::difftime(until, now) / 86400.0;
            char when[16];
            std::strftime(when, sizeof(when), "%Y-%m-%d", std::gmtime(&until));
            if (days < 30) {
                d.add(Verdict::Warn, "keys",
                      fmt::format("node {}: valid, but only until {} ({:.0f} days): issue new keys with tritonz keys", n,
                                  when, days));
            } else {
                d.add(Verdict::Ok, "keys", fmt::format("node {}: valid until {}, signed by the CA, key matches", n, when));
            }
        } catch (const DdsError& e) {
            d.add(Verdict::Fail, "keys", fmt::format("node {}: {}", n, e.what()));
        }
    }
}

}  // namespace

std::vector<Finding> run_doctor(const DoctorInput& input, DeviceProbe& probe) {
    std::vector<Finding> out;
    Doctor d(probe, out);
    check_services(d, input.config_dir);
    check_clock(d, input.clock);
    check_data_space(d, input.dds);
    check_keys(d, input.dds, input.clock.now);
    return out;
}

std::string render_findings(const std::vector<Finding>& findings) {
    std::string out;
    for (const auto& f : findings) {
        const char* tag = f.verdict == Verdict::Ok     ? "ok"
                          : f.verdict == Verdict::Note ? "-"
                          : f.verdict == Verdict::Warn ? "WARN"
                                                       : "FAIL";
        out += fmt::format("{:<5} {:<13} {}\n", tag, f.subject, f.text);
    }
    return out;
}

bool any_failed(const std::vector<Finding>& findings) {
    for (const auto& f : findings) {
        if (f.verdict == Verdict::Fail) {
            return true;
        }
    }
    return false;
}

}  // namespace tritonz::cli
