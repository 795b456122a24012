#pragma once
// Gamepads through SDL2's GameController API (its controller database gives every common pad the
// same layout), with no window: the joystick and event subsystems only. Also SDL's virtual pad
// (SDL_JoystickAttachVirtualEx), which tests and demos drive from a script of lines.

#include <SDL2/SDL.h>

#include <optional>
#include <string>

#include "gamepad_pilot.hpp"

namespace tritonz::cli {

class SdlGamepad {
public:
    // `wanted`: "" the first pad; digits, the pad at that device index; else the first pad whose
    // name contains it (any case). Throws std::runtime_error when SDL cannot start.
    explicit SdlGamepad(std::string wanted);
    ~SdlGamepad();
    SdlGamepad(const SdlGamepad&) = delete;
    SdlGamepad& operator=(const SdlGamepad&) = delete;

    struct Poll {
        std::optional<PadReport> report;  // the open pad's state (buttons pressed since the last poll count as held)
        std::optional<std::string> lost;  // the open pad went away: why
        std::optional<std::string> opened;  // a pad was opened: its name
    };
    // Handles SDL's events, opens a matching pad if none is open, and reads the open one.
    Poll poll();
    std::string wanted_text() const;

    // SDL's virtual pad, in this process. Values as PadReport's: sticks -1..1, triggers 0..1.
    bool attach_virtual();
    void detach_virtual();
    void set_virtual_axis(int axis, double value);
    void set_virtual_button(int button, bool down);

private:
    bool matches(int device_index) const;
    void close(const std::string& why, Poll& out);

    std::string wanted_;
    std::optional<int> wanted_index_;  // wanted_ as a device index, when it is one
    SDL_GameController* pad_ = nullptr;
    SDL_JoystickID pad_id_ = -1;
    std::array<bool, kPadButtons> pressed_{};  // down events since the last poll
    SDL_Joystick* virtual_ = nullptr;
    SDL_JoystickID virtual_id_ = -1;
};

// Lines from a file or FIFO (read as they come, never blocking) that drive the virtual pad:
// "axis NAME VALUE", "button NAME 0|1", "detach", "attach". A line it cannot read is reported
// and skipped. A button's second change in one batch waits for the next poll, so a press and its
// release written between two polls are still a press SDL sees.
class VirtualPadScript {
public:
    explicit VirtualPadScript(const std::string& path);  // throws std::runtime_error if it cannot open it
    ~VirtualPadScript();
    VirtualPadScript(const VirtualPadScript&) = delete;
    VirtualPadScript& operator=(const VirtualPadScript&) = delete;
    // Applies every complete line that arrived; returns one message per line it refused.
    std::vector<std::string> apply(SdlGamepad& pad);

private:
    std::string path_;
    int fd_ = -1;
    std::string pending_;
};

}  // namespace tritonz::cli
