#include "gamepad_sdl.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace tritonz::cli {

static_assert(SDL_CONTROLLER_AXIS_LEFTX == 0 && SDL_CONTROLLER_AXIS_TRIGGERRIGHT == kPadAxes - 1,
              "kPadAxisNames follows SDL_GameControllerAxis");
static_assert(SDL_CONTROLLER_BUTTON_A == 0 && SDL_CONTROLLER_BUTTON_DPAD_RIGHT == kPadButtons - 1,
              "kPadButtonNames follows SDL_GameControllerButton");

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

}  // namespace

SdlGamepad::SdlGamepad(std::string wanted) : wanted_(std::move(wanted)) {
    int index = 0;
    const auto [end, ec] = std::from_chars(wanted_.data(), wanted_.data() + wanted_.size(), index);
    if (!wanted_.empty() && ec == std::errc() && end == wanted_.data() + wanted_.size()) {
        wanted_index_ = index;
    }
    // Ctrl-C stays ours (SDL would turn it into an SDL_QUIT event), and there is no window whose
    // focus pad input would wait for.
    SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");
    SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
    if (SDL_Init(SDL_INIT_GAMECONTROLLER) != 0) {
        throw std::runtime_error(std::string("SDL cannot read gamepads: ") + SDL_GetError());
    }
}

SdlGamepad::~SdlGamepad() {
    if (pad_ != nullptr) {
        SDL_GameControllerClose(pad_);
    }
    detach_virtual();
    SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);  // counted: another SdlGamepad keeps its own
}

std::string SdlGamepad::wanted_text() const {
    return wanted_.empty() ? "any gamepad" : wanted_index_ ? "the gamepad at index " + wanted_ : "a gamepad named like '" + wanted_ + "'";
}

bool SdlGamepad::matches(int device_index) const {
    if (!SDL_IsGameController(device_index)) {
        return false;
    }
    if (wanted_.empty()) {
        return true;
    }
    if (wanted_index_) {
        return device_index == *wanted_index_;
    }
    const char* name = SDL_GameControllerNameForIndex(device_index);
    return name != nullptr && lower(name).find(lower(wanted_)) != std::string::npos;
}

void SdlGamepad::close(const std::string& why, Poll& out) {
    if (pad_ != nullptr) {
        SDL_GameControllerClose(pad_);
        pad_ = nullptr;
        pad_id_ = -1;
        out.lost = why;
    }
}

SdlGamepad::Poll SdlGamepad::poll() {
    Poll out;
    SDL_Event e;
    while (SDL_PollEvent(&e) != 0) {
        if (e.type == SDL_CONTROLLERDEVICEREMOVED && pad_ != nullptr && e.cdevice.which == pad_id_) {
            close("unplugged", out);
        } else if (e.type == SDL_CONTROLLERBUTTONDOWN && e.cbutton.which == pad_id_ && e.cbutton.button < kPadButtons) {
            pressed_[e.cbutton.button] = true;
        }
    }
    if (pad_ != nullptr && !SDL_GameControllerGetAttached(pad_)) {
        close("no longer attached", out);
    }
    if (pad_ == nullptr) {
        for (int i = 0; i < SDL_NumJoysticks(); ++i) {
            if (!matches(i)) {
                continue;
            }
            pad_ = SDL_GameControllerOpen(i);
            if (pad_ != nullptr) {
                pad_id_ = SDL_JoystickInstanceID(SDL_GameControllerGetJoystick(pad_));
                const char* name = SDL_GameControllerName(pad_);
                out.opened = fmt::format("{} (index {})", name != nullptr ? name : "unnamed pad", i);
                pressed_ = {};
                // Its state as it is now (a stick held as it is plugged in), not the zeros it opens with.
                SDL_GameControllerUpdate();
                break;
            }
        }
    }
    if (pad_ == nullptr) {
        return out;
    }
    PadReport r;
    for (int a = 0; a < kPadAxes; ++a) {
        // Not clamped: a value a pad should not send is GamepadPilot's to refuse (-32768 is within its slack).
        r.axes[static_cast<std::size_t>(a)] = SDL_GameControllerGetAxis(pad_, static_cast<SDL_GameControllerAxis>(a)) / 32767.0;
    }
    for (int b = 0; b < kPadButtons; ++b) {
        const auto i = static_cast<std::size_t>(b);
        r.buttons[i] = SDL_GameControllerGetButton(pad_, static_cast<SDL_GameControllerButton>(b)) != 0 || pressed_[i];
    }
    pressed_ = {};
    out.report = r;
    return out;
}

bool SdlGamepad::attach_virtual() {
    if (virtual_ != nullptr) {
        return true;
    }
    SDL_VirtualJoystickDesc desc;
    SDL_zero(desc);
    desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
    desc.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
    desc.naxes = kPadAxes;
    desc.nbuttons = kPadButtons;
    // Axis and button i of the virtual device are the controller's axis and button i.
    desc.axis_mask = (1u << kPadAxes) - 1;
    desc.button_mask = (1u << kPadButtons) - 1;
    desc.name = "TritonZ virtual pad";
    const int index = SDL_JoystickAttachVirtualEx(&desc);
    if (index < 0) {
        return false;
    }
    virtual_ = SDL_JoystickOpen(index);
    if (virtual_ == nullptr) {
        SDL_JoystickDetachVirtual(index);
        return false;
    }
    virtual_id_ = SDL_JoystickInstanceID(virtual_);
    for (int a = kFirstTrigger; a < kPadAxes; ++a) {
        set_virtual_axis(a, 0.0);  // triggers at rest
    }
    return true;
}

void SdlGamepad::detach_virtual() {
    if (virtual_ == nullptr) {
        return;
    }
    SDL_JoystickClose(virtual_);
    virtual_ = nullptr;
    for (int i = 0; i < SDL_NumJoysticks(); ++i) {
        if (SDL_JoystickGetDeviceInstanceID(i) == virtual_id_) {
            SDL_JoystickDetachVirtual(i);
            break;
        }
    }
    virtual_id_ = -1;
}

void SdlGamepad::set_virtual_axis(int axis, double value) {
    if (virtual_ == nullptr) {
        return;
    }
    // Triggers travel the joystick's whole range (rest is its minimum); SDL halves it for the pad.
    const double raw = axis >= kFirstTrigger ? -32768.0 + value * 65535.0 : value * 32767.0;
    SDL_JoystickSetVirtualAxis(virtual_, axis, static_cast<Sint16>(std::clamp(std::lround(raw), -32768L, 32767L)));
}

void SdlGamepad::set_virtual_button(int button, bool down) {
    if (virtual_ != nullptr) {
        SDL_JoystickSetVirtualButton(virtual_, button, down ? SDL_PRESSED : SDL_RELEASED);
    }
}

VirtualPadScript::VirtualPadScript(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0) {
        throw std::runtime_error("cannot read the virtual pad's script " + path + ": " + std::strerror(errno));
    }
}

VirtualPadScript::~VirtualPadScript() {
    if (fd_ >= 0) {
        ::close(fd_);
    }
}

std::vector<std::string> VirtualPadScript::apply(SdlGamepad& pad) {
    std::vector<std::string> refused;
    char buf[512];
    ssize_t n;
    while ((n = ::read(fd_, buf, sizeof(buf))) > 0) {
        pending_.append(buf, static_cast<std::size_t>(n));
    }
    std::size_t end;
    std::array<bool, kPadButtons> changed{};
    while ((end = pending_.find('\n')) != std::string::npos) {
        const std::string line = pending_.substr(0, end);
        std::istringstream in(line);
        std::string verb, name;
        double value = 0;
        in >> verb;
        if (verb == "button") {
            std::string b;
            std::istringstream peek(line);
            peek >> verb >> b;
            const int i = pad_name_index(b, kPadButtonNames);
            if (i >= 0 && changed[static_cast<std::size_t>(i)]) {
                break;  // this line and the rest at the next poll
            }
            if (i >= 0) {
                changed[static_cast<std::size_t>(i)] = true;
            }
        }
        pending_.erase(0, end + 1);
        if (verb.empty()) {
            continue;
        }
        if (verb == "attach") {
            if (!pad.attach_virtual()) {
                refused.push_back(std::string("virtual pad: SDL cannot attach it: ") + SDL_GetError());
            }
        } else if (verb == "detach") {
            pad.detach_virtual();
        } else if (verb == "axis" && in >> name >> value && std::isfinite(value) && pad_name_index(name, kPadAxisNames) >= 0) {
            pad.set_virtual_axis(pad_name_index(name, kPadAxisNames), value);
        } else if (verb == "button" && in >> name >> value && pad_name_index(name, kPadButtonNames) >= 0) {
            pad.set_virtual_button(pad_name_index(name, kPadButtonNames), value != 0);
        } else {
            refused.push_back("virtual pad: cannot read '" + line + "' (axis NAME VALUE | button NAME 0|1 | attach | detach)");
        }
    }
    return refused;
}

}  // namespace tritonz::cli
