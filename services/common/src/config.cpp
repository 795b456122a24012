#include "tritonz/common/config.hpp"

#include "tritonz/common/yaml_strict.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tritonz {

namespace {
std::string format_number(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
}
}  // namespace

ConfigSection::ConfigSection(std::shared_ptr<Shared> shared, YAML::Node node, std::string path)
    : shared_(std::move(shared)), node_(std::move(node)), path_(std::move(path)) {}

ConfigSection ConfigSection::load_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) {
        throw ConfigError(path + ": cannot open config file");
    }
    std::stringstream buffer;
    buffer << in.rdbuf();
    return from_string(buffer.str(), path);
}

ConfigSection ConfigSection::from_string(const std::string& text, const std::string& origin) {
    auto shared = std::make_shared<Shared>();
    shared->origin = origin;
    try {
        shared->root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
    }
    if (shared->root.IsNull()) {
        shared->root = YAML::Node(YAML::NodeType::Map);
    }
    if (!shared->root.IsMap()) {
        throw ConfigError(origin + ":1: the top level must be a mapping of keys to values");
    }
    if (const auto d = find_duplicate_key(shared->root)) {
        throw ConfigError(origin + ":" + std::to_string(d->second_line) + ": " + d->path + ": given twice (first on line " +
                          std::to_string(d->first_line) + ")");
    }
    YAML::Node root = shared->root;
    return ConfigSection(std::move(shared), root, "");
}

std::string ConfigSection::full(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
}

std::string ConfigSection::where(const YAML::Node& node) const {
    const auto mark = node.Mark();
    if (mark.line < 0) {
        return shared_->origin;
    }
    return shared_->origin + ":" + std::to_string(mark.line + 1);
}

void ConfigSection::fail(const std::string& key, const std::string& reason) const {
    YAML::Node node = node_.IsMap() ? YAML::Node(node_[key]) : YAML::Node();
    const std::string at = (node.IsDefined() && !node.IsNull()) ? where(node) : where(node_);
    throw ConfigError(at + ": " + full(key) + ": " + reason);
}

YAML::Node ConfigSection::lookup(const std::string& key) const {
    if (!node_.IsMap()) {
        return YAML::Node(YAML::NodeType::Undefined);
    }
    shared_->read_paths.insert(full(key));
    YAML::Node child = node_[key];
    return child;
}

bool ConfigSection::has(const std::string& key) const {
    return node_.IsMap() && node_[key].IsDefined();
}

double ConfigSection::scalar_number(const std::string& key, const YAML::Node& node, double min,
                                    double max) const {
    if (!node.IsScalar()) {
        fail(key, "must be a number");
    }
    double value = 0;
    try {
        value = node.as<double>();
    } catch (const YAML::Exception&) {
        fail(key, "must be a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(value)) {
        fail(key, "must be a finite number, got '" + node.Scalar() + "'");
    }
    if (value < min || value > max) {
        fail(key, "must be between " + format_number(min) + " and " + format_number(max) + ", got " +
                      node.Scalar());
    }
    return value;
}

double ConfigSection::number(const std::string& key, double fallback, double min, double max) const {
    const YAML::Node node = lookup(key);
    if (!node.IsDefined() || node.IsNull()) {
        return fallback;
    }
    return scalar_number(key, node, min, max);
}

double ConfigSection::required_number(const std::string& key, double min, double max) const {
    const YAML::Node node = lookup(key);
    if (!node.IsDefined() || node.IsNull()) {
        fail(key, "is required");
    }
    return scalar_number(key, node, min, max);
}

long ConfigSection::integer(const std::string& key, long fallback, long min, long max) const {
    const YAML::Node node = lookup(key);
    if (!node.IsDefined() || node.IsNull()) {
        return fallback;
    }
    long value = 0;
    try {
        value = node.as<long>();
    } catch (const YAML::Exception&) {
        fail(key, "must be a whole number, got '" + (node.IsScalar() ? node.Scalar() : std::string("a list or map")) + "'");
    }
    if (value < min || value > max) {
        fail(key, "must be between " + std::to_string(min) + " and " + std::to_string(max) + ", got " +
                      std::to_string(value));
    }
    return value;
}

bool ConfigSection::boolean(const std::string& key, bool fallback) const {
    const YAML::Node node = lookup(key);
    if (!node.IsDefined() || node.IsNull()) {
        return fallback;
    }
    try {
        return node.as<bool>();
    } catch (const YAML::Exception&) {
        fail(key, "must be true or false, got '" + (node.IsScalar() ? node.Scalar() : std::string("a list or map")) + "'");
    }
}

std::string ConfigSection::text(const std::string& key, const std::string& fallback) const {
    const YAML::Node node = lookup(key);
    if (!node.IsDefined() || node.IsNull()) {
        return fallback;
    }
    if (!node.IsScalar()) {
        fail(key, "must be a text value");
    }
    return node.Scalar();
}

std::string ConfigSection::choice(const std::string& key, const std::string& fallback,
                                  const std::vector<std::string>& allowed) const {
    std::string value = text(key, fallback);
    for (const auto& a : allowed) {
        if (a == value) {
            return value;
        }
    }
    std::string list;
    for (const auto& a : allowed) {
        list += (list.empty() ? "" : ", ") + a;
    }
    fail(key, "must be one of " + list + ", got '" + value + "'");
}

std::vector<double> ConfigSection::numbers(const std::string& key, std::size_t count, double min,
                                           double max) const {
    const YAML::Node node = lookup(key);
    if (!node.IsDefined() || !node.IsSequence() || node.size() != count) {
        fail(key, "must be a list of " + std::to_string(count) + " numbers");
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < count; ++i) {
        out.push_back(scalar_number(key, node[i], min, max));
    }
    return out;
}

std::string ConfigSection::file_path(const std::string& key, const std::string& fallback, Missing missing) const {
    const std::filesystem::path file = text(key, fallback);
    if (file.empty()) {
        return {};
    }
    const std::filesystem::path resolved =
        file.is_absolute() ? file : std::filesystem::path(shared_->origin).parent_path() / file;
    std::error_code ec;
    if (missing == Missing::Error && !std::filesystem::is_regular_file(resolved, ec)) {
        // A config copied alone to another folder lands here: say which key names the file,
        // and where it was looked for.
        const bool set_here = node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
        fail(key, "cannot open '" + resolved.string() + "'" +
                      (file.is_absolute() ? std::string{}
                       : set_here         ? std::string(" (a relative path is taken from this config file's folder)")
                                          : " (not set: the default " + file.string() +
                                                " is taken from this config file's folder)"));
    }
    return resolved.string();
}

ConfigSection ConfigSection::section(const std::string& key) const {
    YAML::Node node = lookup(key);
    if (!node.IsDefined() || node.IsNull()) {
        return ConfigSection(shared_, YAML::Node(YAML::NodeType::Map), full(key));
    }
    if (!node.IsMap()) {
        fail(key, "must be a mapping of keys to values");
    }
    return ConfigSection(shared_, node, full(key));
}

std::vector<ConfigSection> ConfigSection::list(const std::string& key) const {
    YAML::Node node = lookup(key);
    std::vector<ConfigSection> out;
    if (!node.IsDefined() || node.IsNull()) {
        return out;
    }
    if (!node.IsSequence()) {
        fail(key, "must be a list");
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
        const std::string item_path = full(key) + "[" + std::to_string(i) + "]";
        shared_->read_paths.insert(item_path);
        if (!node[i].IsMap()) {
            throw ConfigError(where(node[i]) + ": " + item_path + ": must be a mapping of keys to values");
        }
        out.push_back(ConfigSection(shared_, node[i], item_path));
    }
    return out;
}

void ConfigSection::check_unread(const YAML::Node& node, const std::string& path) const {
    if (node.IsMap()) {
        for (const auto& kv : node) {
            const std::string key = kv.first.Scalar();
            const std::string child = path.empty() ? key : path + "." + key;
            if (shared_->read_paths.count(child) == 0) {
                throw ConfigError(where(kv.first) + ": " + child + ": unknown key");
            }
            check_unread(kv.second, child);
        }
    } else if (node.IsSequence()) {
        for (std::size_t i = 0; i < node.size(); ++i) {
            const std::string child = path + "[" + std::to_string(i) + "]";
            if (shared_->read_paths.count(child) != 0) {
                check_unread(node[i], child);
            }
        }
    }
}

void ConfigSection::reject_unknown_keys() const {
    check_unread(node_, path_);
}

}  // namespace tritonz
