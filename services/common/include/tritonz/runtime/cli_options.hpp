#pragma once
// The data-space options every TritonZ program takes, declared once for CLI11, and the checks
// and usage errors every program's options share.

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include <charconv>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>

#include "tritonz/runtime/participant.hpp"

namespace tritonz {

// Exit codes of every TritonZ program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

// The one line a usage error prints: "PROGRAM[ VERB...]: WHAT", naming the option or argument at
// fault, without CLI11's "Run with --help" (every program has --help; the line is the reason).
std::string usage_line(const CLI::App& app, const CLI::ParseError& e, const std::string& program);

// Gives the exit code of a parse error: 0 after printing --help or --version, kExitUsage after
// printing usage_line for every usage error (CLI11's own codes are 105-114).
int usage_exit(const CLI::App& app, const CLI::ParseError& e, const std::string& program);

// Option checks whose messages say what is wanted and what was given, e.g.
// "--count: must be a whole number of at least 1, not '0'". CLI11's own print ranges such as
// "0.000000 to 1797693134862315708145..." and "Check ... FAILED".
// The whole of `text` as a finite number, or nullopt ("", "1x", "nan", "inf").
std::optional<double> parse_finite(const std::string& text);

namespace checks {
// A number from lo to hi; whole numbers only when T is an integer type.
template <typename T>
CLI::Validator in_range(T lo, T hi) {
    static_assert(std::is_arithmetic_v<T>);
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
            bool ok = false;
            if constexpr (std::is_integral_v<T>) {
                T value{};
                const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
                ok = ec == std::errc{} && end == text.data() + text.size() && value >= lo && value <= hi;
                if (ok) {
                    return {};
                }
                return hi == std::numeric_limits<T>::max()
                           ? fmt::format("must be a whole number of at least {}, not '{}'", lo, text)
                           : fmt::format("must be a whole number from {} to {}, not '{}'", lo, hi, text);
            } else {
                const auto value = parse_finite(text);
                ok = value && *value >= lo && *value <= hi;
                if (ok) {
                    return {};
                }
                return fmt::format("must be a number from {} to {}, not '{}'", lo, hi, text);
            }
        },
        hi == std::numeric_limits<T>::max() ? fmt::format("at least {}", lo) : fmt::format("{} to {}", lo, hi));
}
template <typename T>
CLI::Validator at_least(T lo) {
    return in_range<T>(lo, std::numeric_limits<T>::max());
}
// A number over 0 (durations, rates).
CLI::Validator positive();
// 0 or more.
CLI::Validator non_negative();
// One of the listed words.
CLI::Validator one_of(std::initializer_list<std::string> words);
// Rejects a positional that looks like an option ("-1", "-x"): CLI11 takes a negative number for
// a positional's value, and the error would then blame the next word.
CLI::Validator not_an_option();
}  // namespace checks

// Fast DDS logs only errors from here on (its warnings, e.g. about deadlines, would clutter a
// tool's output meant for people).
void dds_log_errors_only();

// Adds --domain, --vehicle and --profiles to `app`, with defaults from the environment.
inline void add_dds_options(CLI::App& app, DdsOptions& options) {
    app.add_option("--domain", options.domain, "DDS domain id (env TRITONZ_DOMAIN)")
        ->check(checks::in_range(0, 232))
        ->capture_default_str();
    app.add_option("--vehicle", options.vehicle, "vehicle name; entities live in partition tritonz/<vehicle> (env TRITONZ_VEHICLE)")
        ->capture_default_str();
    app.add_option("--profiles", options.profiles_file,
                   "QoS profiles: lan, tether, or a Fast DDS XML file (env TRITONZ_PROFILE, "
                   "FASTDDS_DEFAULT_PROFILES_FILE; default: lan)");
}

}  // namespace tritonz
