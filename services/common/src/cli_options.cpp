#include "tritonz/runtime/cli_options.hpp"

#include <cmath>
#include <cstdlib>
#include <iostream>

namespace tritonz {

namespace {
// What follows "PREFIX" in CLI11's message, e.g. the words after "not expected: ".
std::string after(const std::string& text, const std::string& prefix) {
    const auto at = text.find(prefix);
    return at == std::string::npos ? std::string{} : text.substr(at + prefix.size());
}

std::string one_line(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) {
        text.pop_back();
    }
    for (auto at = text.find('\n'); at != std::string::npos; at = text.find('\n', at)) {
        text.replace(at, 1, "; ");
    }
    return text;
}
}  // namespace

std::string usage_line(const CLI::App& app, const CLI::ParseError& e, const std::string& program) {
    std::string where = program;
    std::string verb;
    for (const CLI::App* level = &app; !level->get_subcommands().empty();) {
        level = level->get_subcommands().front();
        verb = level->get_name();
        where += " " + verb;
    }
    std::string what = e.what();
    if (!verb.empty() && what.rfind(verb + ": ", 0) == 0) {
        what.erase(0, verb.size() + 2);  // `mode`'s argument is called mode: "tritonz mode: must be..."
    }
    if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
        // "The following argument(s) was (were) not expected: a b"
        const std::string words = after(what, "expected: ");
        what = !words.empty() && words.front() == '-' ? "unknown option '" + words.substr(0, words.find(' ')) + "'"
                                                      : "unexpected argument '" + words + "'";
    } else if (dynamic_cast<const CLI::ConversionError*>(&e) != nullptr) {
        // "Could not convert: NAME = VALUE"
        const std::string rest = after(what, "convert: ");
        const auto eq = rest.find(" = ");
        if (eq != std::string::npos) {
            what = rest.substr(0, eq) + ": '" + rest.substr(eq + 3) + "' is not a valid value";
        }
    }
    return where + ": " + one_line(what);
}

int usage_exit(const CLI::App& app, const CLI::ParseError& e, const std::string& program) {
    if (e.get_exit_code() == 0) {
        return app.exit(e) == 0 ? kExitOk : kExitUsage;  // --help, --version
    }
    std::cerr << usage_line(app, e, program) << "\n";
    return kExitUsage;
}

std::optional<double> parse_finite(const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value)) {
        return std::nullopt;
    }
    return value;
}

namespace checks {

CLI::Validator positive() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            const auto value = parse_finite(text);
            if (value && *value > 0) {
                return {};
            }
            return "must be a number over 0, not '" + text + "'";
        },
        "over 0");
}

CLI::Validator non_negative() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            const auto value = parse_finite(text);
            if (value && *value >= 0) {
                return {};
            }
            return "must be 0 or more, not '" + text + "'";
        },
        "0 or more");
}

CLI::Validator one_of(std::initializer_list<std::string> words) {
    std::vector<std::string> list(words);
    std::string joined;
    for (const auto& w : list) {
        joined += (joined.empty() ? "" : ", ") + w;
    }
    return CLI::Validator(
        [list, joined](std::string& text) -> std::string {
            for (const auto& w : list) {
                if (text == w) {
                    return {};
                }
            }
            return "must be one of " + joined + ", not '" + text + "'";
        },
        "one of " + joined);
}

CLI::Validator not_an_option() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            if (!text.empty() && text.front() == '-') {
                return "'" + text + "' is an unknown option";
            }
            return {};
        },
        "");
}

}  // namespace checks

}  // namespace tritonz
