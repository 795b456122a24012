#pragma once
// The topside's data-space settings in a file, so a laptop user does not export TRITONZ_PROFILE,
// TRITONZ_PEERS and TRITONZ_KEYS in every shell: $TRITONZ_TOPSIDE_CONFIG if set, else
// ($XDG_CONFIG_HOME or ~/.config)/tritonz/topside.yaml, else /etc/tritonz/topside.yaml. Every
// `tritonz` verb starts from it; the environment overrides the file, and options override both.

#include <map>
#include <set>
#include <string>

#include "tritonz/runtime/participant.hpp"

namespace tritonz::cli {

// The settings a topside file may hold, in the order `tritonz config show` lists them.
inline constexpr const char* kTopsideSettings[] = {"vehicle", "domain", "profile", "peers", "addresses", "keys", "node"};

struct TopsideConfig {
    std::string origin;                         // the file read; empty: none was found
    std::set<std::string> given;  // the settings the file holds
    DdsOptions options;           // the defaults with the file's values over them

    // Strict: an unknown key, a domain out of 0..232, a keys directory that is not there are
    // ConfigErrors naming the file and line. Relative paths are from the file's folder.
    static TopsideConfig load(const std::string& path);
    // The first file of the search order that exists; none: the defaults, origin empty.
    static TopsideConfig find();
};

// Where each setting in force came from: "default", the file's path, "environment VAR" or
// "option --x"; filled by the file and the environment here, by the options after parsing.
struct SettingSources {
    std::map<std::string, std::string> from;
    std::string of(const std::string& setting) const;
};

// The file's options with the environment over them, and where each setting came from.
DdsOptions topside_options(const TopsideConfig& file, SettingSources& sources);

// `tritonz config show`: each setting, its value in force and where it came from, one line each.
std::string render_settings(const DdsOptions& options, const SettingSources& sources, const std::string& file_origin);

}  // namespace tritonz::cli
