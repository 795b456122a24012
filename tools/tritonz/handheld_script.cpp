#include "handheld_script.hpp"

#include <cmath>
#include <sstream>

namespace tritonz::cli {

namespace {

std::uint16_t button_bits(const std::string& name, const gateway::MappingConfig& mapping) {
    if (name == "all") {
        return 0xFFFF;
    }
    if (name.size() >= 2 && name[0] == 'b' && name.find_first_not_of("0123456789", 1) == std::string::npos) {
        const int bit = std::stoi(name.substr(1));
        if (bit <= 15) {
            return static_cast<std::uint16_t>(1U << bit);
        }
    }
    std::string known;
    for (std::size_t i = 0; i < gateway::kButtonActions; ++i) {
        const auto a = static_cast<gateway::ButtonAction>(i);
        if (gateway::action_key(a) == name) {
            if (mapping.bit[i] < 0) {
                throw ScriptError("button '" + name + "' is not mapped in the gateway's config");
            }
            return static_cast<std::uint16_t>(1U << mapping.bit[i]);
        }
        known += (known.empty() ? "" : ", ") + gateway::action_key(a);
    }
    throw ScriptError("unknown button '" + name + "' (" + known + ", all, or b0-b15)");
}

double seconds_arg(std::istringstream& in, const std::string& verb, double fallback) {
    std::string s;
    if (!(in >> s)) {
        if (fallback >= 0) {
            return fallback;
        }
        throw ScriptError(verb + " needs SECONDS");
    }
    try {
        std::size_t used = 0;
        const double v = std::stod(s, &used);
        if (used == s.size() && std::isfinite(v) && v >= 0 && v <= 3600) {
            return v;
        }
    } catch (const std::exception&) {
    }
    throw ScriptError(verb + ": '" + s + "' is not a number of seconds (0-3600)");
}

}  // namespace

std::vector<HandheldStep> parse_handheld_line(const std::string& raw, const gateway::MappingConfig& mapping) {
    using K = HandheldStep::Kind;
    const std::string line = raw.substr(0, raw.find('#'));
    std::istringstream in(line);
    std::string verb;
    if (!(in >> verb)) {
        return {};
    }
    std::vector<HandheldStep> steps;
    if (verb == "press" || verb == "release") {
        std::uint16_t bits = 0;
        for (std::string name; in >> name;) {
            bits |= button_bits(name, mapping);
        }
        if (bits == 0) {
            throw ScriptError(verb + " needs a button");
        }
        steps.push_back({verb == "press" ? K::Press : K::Release, bits});
        return steps;
    }
    if (verb == "tap") {
        std::string name;
        if (!(in >> name)) {
            throw ScriptError("tap needs a button");
        }
        const auto bits = button_bits(name, mapping);
        const double hold = seconds_arg(in, "tap", 0.3);
        steps = {{K::Press, bits}, {K::Wait, 0, hold}, {K::Release, bits}};
    } else if (verb == "wait" || verb == "silent" || verb == "unplug" || verb == "reboot") {
        const K kind = verb == "wait" ? K::Wait : verb == "silent" ? K::Silent : verb == "unplug" ? K::Unplug : K::Reboot;
        steps.push_back({kind, 0, seconds_arg(in, verb, -1)});
    } else if (verb == "corrupt" || verb == "replay") {
        int n = 0;
        if (!(in >> n) || n < 1 || n > 100000) {
            throw ScriptError(verb + " needs a count of frames (1-100000)");
        }
        steps.push_back({verb == "corrupt" ? K::Corrupt : K::Replay, 0, 0, n});
    } else if (verb == "quit") {
        steps.push_back({K::Quit});
    } else {
        throw ScriptError("unknown command '" + verb + "' (press, release, tap, wait, silent, unplug, reboot, corrupt, replay, quit)");
    }
    if (std::string extra; in >> extra) {
        throw ScriptError(verb + ": unexpected '" + extra + "'");
    }
    return steps;
}

}  // namespace tritonz::cli
