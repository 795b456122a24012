#pragma once
// Raw, unechoed keys for an interactive verb (teleop, handheld); the terminal is restored
// however the verb ends.
#include <termios.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace tritonz::cli {

class RawTerminal {
public:
    explicit RawTerminal(const std::string& verb) {
        if (!isatty(STDIN_FILENO) || tcgetattr(STDIN_FILENO, &saved_) != 0) {
            throw std::runtime_error(verb + " needs an interactive terminal on standard input");
        }
        termios raw = saved_;
        raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));  // ISIG stays: Ctrl-C still stops us cleanly
        raw.c_cc[VMIN] = 0;
        raw.c_cc[VTIME] = 0;
        tcsetattr(STDIN_FILENO, TCSANOW, &raw);
    }
    ~RawTerminal() { tcsetattr(STDIN_FILENO, TCSANOW, &saved_); }
    RawTerminal(const RawTerminal&) = delete;
    RawTerminal& operator=(const RawTerminal&) = delete;

private:
    termios saved_{};
};

}  // namespace tritonz::cli
