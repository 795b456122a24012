#include "gamepad_mapping.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "config_paths.hpp"

namespace tritonz::cli {

namespace {

std::vector<std::string> with_none(const auto& names) {
    std::vector<std::string> out(names.begin(), names.end());
    out.emplace_back("none");
    return out;
}

}  // namespace

double shape_axis(double raw, const AxisMapping& m) {
    const double v = m.invert ? -raw : raw;
    const double a = std::min(1.0, std::abs(v));
    if (a <= m.deadband) {
        return 0.0;
    }
    const double x = (a - m.deadband) / (1.0 - m.deadband);
    const double y = (1.0 - m.expo) * x + m.expo * x * x * x;
    return std::copysign(y, v);
}

GamepadMapping GamepadMapping::defaults() {
    GamepadMapping m;
    m.drive[0] = {3, true, 0.08, 0.3};   // surge: right stick up is forward (SDL's up is -1)
    m.drive[1] = {2, false, 0.08, 0.3};  // sway: right stick right
    m.drive[2] = {1, false, 0.08, 0.3};  // heave: left stick up is up (heave + is down, as the stick)
    m.drive[3] = {0, false, 0.08, 0.3};  // yaw: left stick right turns right
    const auto b = [](std::string_view n) { return pad_name_index(n, kPadButtonNames); };
    m.buttons = {b("start"), b("back"), b("b"), b("a"), b("rightshoulder"), b("leftshoulder"), b("x"),
                 b("dpdown"), b("dpup"), b("dpleft"), b("dpright")};
    return m;
}

GamepadMapping GamepadMapping::load(const std::string& path) {
    const auto config = ConfigSection::load_file(path);
    GamepadMapping m = defaults();
    m.origin = path;
    const auto axes = config.section("axes");
    std::array<std::string, kPadAxes> used_by{};
    for (std::size_t i = 0; i < kDriveAxisNames.size(); ++i) {
        const std::string name(kDriveAxisNames[i]);
        const auto s = axes.section(name);
        auto& a = m.drive[i];
        const auto axis = s.choice("axis", std::string(kPadAxisNames[static_cast<std::size_t>(a.axis)]),
                                   std::vector<std::string>(kPadAxisNames.begin(), kPadAxisNames.end()));
        a.axis = pad_name_index(axis, kPadAxisNames);
        a.invert = s.boolean("invert", a.invert);
        a.deadband = s.number("deadband", a.deadband, 0.0, 0.5);
        a.expo = s.number("expo", a.expo, 0.0, 1.0);
        auto& other = used_by[static_cast<std::size_t>(a.axis)];
        if (!other.empty()) {
            s.fail("axis", s.has("axis") ? fmt::format("{} already drives {}", axis, other)
                                         : fmt::format("{}, its default, now drives {}: give {} another axis", axis, other, name));
        }
        other = name;
    }
    const auto buttons = config.section("buttons");
    std::array<std::string, kPadButtons> pressed_for{};
    for (std::size_t i = 0; i < kPadFunctionNames.size(); ++i) {
        const std::string name(kPadFunctionNames[i]);
        const int current = m.buttons[i];
        const auto button = buttons.choice(name, current < 0 ? "none" : std::string(kPadButtonNames[static_cast<std::size_t>(current)]),
                                           with_none(kPadButtonNames));
        m.buttons[i] = pad_name_index(button, kPadButtonNames);
        if (m.buttons[i] < 0) {
            continue;
        }
        auto& other = pressed_for[static_cast<std::size_t>(m.buttons[i])];
        if (!other.empty()) {
            buttons.fail(name, buttons.has(name) ? fmt::format("{} is already {}", button, other)
                                                 : fmt::format("{}, its default, is now {}: give {} another button, or none", button,
                                                               other, name));
        }
        other = name;
    }
    m.gain_step = config.number("gain_step", m.gain_step, 0.01, 0.5);
    m.initial_gain = config.number("initial_gain", m.initial_gain, 0.1, 1.0);
    config.reject_unknown_keys();
    return m;
}

GamepadMapping GamepadMapping::find(const std::string& path) {
    if (!path.empty()) {
        return load(path);
    }
    if (const auto found = find_config_file("gamepad.yaml")) {
        return load(found->string());
    }
    return defaults();
}

std::string GamepadMapping::yaml() const {
    std::string out = fmt::format(
        "# tritonz teleop --gamepad and the web page's gamepad (from: {}).\n"
        "# Pads in SDL's layout: axes {}; buttons {}, or none.\n"
        "axes:\n",
        origin, fmt::join(kPadAxisNames, " "), fmt::join(kPadButtonNames, " "));
    for (std::size_t i = 0; i < drive.size(); ++i) {
        const auto& a = drive[i];
        out += fmt::format("  {}: {{axis: {}, invert: {}, deadband: {}, expo: {}}}\n", kDriveAxisNames[i],
                           kPadAxisNames[static_cast<std::size_t>(a.axis)], a.invert, a.deadband, a.expo);
    }
    out += "buttons:\n";
    for (std::size_t i = 0; i < buttons.size(); ++i) {
        out += fmt::format("  {}: {}\n", kPadFunctionNames[i],
                           buttons[i] < 0 ? std::string_view("none") : kPadButtonNames[static_cast<std::size_t>(buttons[i])]);
    }
    out += fmt::format("gain_step: {}\ninitial_gain: {}\n", gain_step, initial_gain);
    return out;
}

std::string GamepadMapping::json() const {
    std::vector<std::string> axes, presses;
    for (std::size_t i = 0; i < drive.size(); ++i) {
        const auto& a = drive[i];
        axes.push_back(fmt::format(R"("{}":{{"axis":"{}","invert":{},"deadband":{},"expo":{}}})", kDriveAxisNames[i],
                                   kPadAxisNames[static_cast<std::size_t>(a.axis)], a.invert, a.deadband, a.expo));
    }
    for (std::size_t i = 0; i < buttons.size(); ++i) {
        if (buttons[i] >= 0) {
            presses.push_back(fmt::format(R"("{}":"{}")", kPadFunctionNames[i], kPadButtonNames[static_cast<std::size_t>(buttons[i])]));
        }
    }
    return fmt::format(R"({{"axes":{{{}}},"buttons":{{{}}},"gain_step":{},"initial_gain":{}}})", fmt::join(axes, ","),
                       fmt::join(presses, ","), gain_step, initial_gain);
}

}  // namespace tritonz::cli
