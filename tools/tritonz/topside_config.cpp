#include "topside_config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdlib>
#include <filesystem>

#include "config_paths.hpp"
#include "tritonz/common/config.hpp"

namespace tritonz::cli {

namespace {

std::vector<std::string> split_list(const std::string& text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t comma = text.find(',', start);
        std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        item.erase(0, item.find_first_not_of(" \t"));
        item.erase(item.find_last_not_of(" \t") + 1);
        if (!item.empty()) {
            out.push_back(item);
        }
        if (comma == std::string::npos) {
            break;
        }
        start = comma + 1;
    }
    return out;
}

}  // namespace

TopsideConfig TopsideConfig::load(const std::string& path) {
    const ConfigSection config = ConfigSection::load_file(path);
    TopsideConfig t;
    t.origin = path;
    if (config.has("vehicle")) {
        t.options.vehicle = config.text("vehicle", t.options.vehicle);
        if (t.options.vehicle.empty()) {
            config.fail("vehicle", "must not be empty");
        }
        t.given.insert("vehicle");
    }
    if (config.has("domain")) {
        t.options.domain = static_cast<int>(config.integer("domain", 0, 0, 232));
        t.given.insert("domain");
    }
    if (config.has("profile")) {
        // A shipped profile by name, or a Fast DDS XML file (then relative to this file).
        const std::string p = config.text("profile", "");
        t.options.profiles_file = p.find('/') == std::string::npos && p.find(".xml") == std::string::npos
                                      ? p
                                      : config.file_path("profile", "");
        t.given.insert("profile");
    }
    if (config.has("peers")) {
        t.options.peers = split_list(config.text("peers", ""));
        t.given.insert("peers");
    }
    if (config.has("addresses")) {
        t.options.addresses = split_list(config.text("addresses", ""));
        t.given.insert("addresses");
    }
    if (config.has("keys")) {
        // A directory, which file_path (files only) does not take; relative, from this file's folder.
        const std::filesystem::path keys = config.text("keys", "");
        t.options.keys_dir = keys.empty() || keys.is_absolute() ? keys.string()
                                                                : (std::filesystem::path(path).parent_path() / keys).string();
        if (!t.options.keys_dir.empty() && !std::filesystem::is_directory(t.options.keys_dir)) {
            config.fail("keys", "'" + t.options.keys_dir + "' is not a directory (make one with `tritonz keys`)");
        }
        t.given.insert("keys");
    }
    if (config.has("node")) {
        t.options.node = config.text("node", "");
        t.given.insert("node");
    }
    config.reject_unknown_keys();
    return t;
}

TopsideConfig TopsideConfig::find() {
    if (const char* named = std::getenv("TRITONZ_TOPSIDE_CONFIG"); named != nullptr && *named != '\0') {
        return load(named);  // named on purpose: a file that is not there is an error
    }
    if (const auto found = find_config_file("topside.yaml")) {
        return load(found->string());
    }
    return {};
}

std::string SettingSources::of(const std::string& setting) const {
    const auto it = from.find(setting);
    return it == from.end() ? "default" : it->second;
}

DdsOptions topside_options(const TopsideConfig& file, SettingSources& sources) {
    for (const auto& setting : file.given) {
        sources.from[setting] = file.origin;
    }
    std::map<std::string, std::string> set_by;
    DdsOptions o = DdsOptions::from_environment(file.options, &set_by);
    for (const auto& [setting, var] : set_by) {
        sources.from[setting] = "environment " + var;
    }
    return o;
}

std::string render_settings(const DdsOptions& o, const SettingSources& sources, const std::string& file_origin) {
    const auto value_of = [&o](const std::string& s) -> std::string {
        if (s == "vehicle") return o.vehicle;
        if (s == "domain") return std::to_string(o.domain);
        if (s == "profile") return o.profiles_file.empty() ? "lan" : o.profiles_file;
        if (s == "peers") return o.peers.empty() ? "(none: multicast discovery only)" : fmt::format("{}", fmt::join(o.peers, ","));
        if (s == "addresses") return o.addresses.empty() ? "(every interface)" : fmt::format("{}", fmt::join(o.addresses, ","));
        if (s == "keys") return o.keys_dir.empty() ? "(none: DDS Security off)" : o.keys_dir;
        return o.node.empty() ? "(by role: topside, web for tritonz web)" : o.node;
    };
    std::string out = fmt::format("topside file: {}\n", file_origin.empty() ? "none found" : file_origin);
    for (const char* s : kTopsideSettings) {
        out += fmt::format("{:<10} {:<40} {}\n", s, value_of(s), sources.of(s));
    }
    return out;
}

}  // namespace tritonz::cli
