#pragma once
// What `tritonz handheld` is told to do, one command a line (from a file, standard input, or
// keys): press and release buttons, wait, fall silent, unplug, send corrupt frames. Buttons are
// named by the gateway's actions (the bits of its config) or as b0-b15.
//   press forward [yaw_right ...]   hold buttons down (until released)
//   release forward | all
//   tap arm [SECONDS]               press, hold 0.3 s (or SECONDS), release
//   wait SECONDS
//   silent SECONDS                  stop transmitting, as out of radio range
//   unplug SECONDS                  close the serial device, reopen it after SECONDS
//   reboot SECONDS                  the handheld off for SECONDS, then on with a new boot id and
//                                   its count from 1 (buttons held stay held)
//   corrupt N                       send the next N frames with one bit flipped
//   replay N                        send, instead of the next N frames, the ones sent 2 s before
//   quit
// `#` starts a comment. A bad line is an error naming the line.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "tritonz/gateway/handheld_mapping.hpp"

namespace tritonz::cli {

struct HandheldStep {
    enum class Kind { Press, Release, Wait, Silent, Unplug, Reboot, Corrupt, Replay, Quit };
    Kind kind;
    std::uint16_t buttons = 0;  // Press, Release
    double seconds = 0;         // Wait, Silent, Unplug, Reboot
    int count = 0;              // Corrupt, Replay
};

class ScriptError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Steps of one line (a tap is three). Throws ScriptError.
std::vector<HandheldStep> parse_handheld_line(const std::string& line, const gateway::MappingConfig& mapping);

}  // namespace tritonz::cli
