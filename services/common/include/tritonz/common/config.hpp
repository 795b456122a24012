#pragma once
// Strict YAML config reading: every key a program reads is declared with its bounds, and any key
// in the file that no one read is an error. A typo in a vehicle config must not silently fall
// back to a default on a machine that drives thrusters.

#include <yaml-cpp/yaml.h>

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace tritonz {

class ConfigError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class ConfigSection {
public:
    // Throws ConfigError naming the file and line when the file is missing or not YAML.
    static ConfigSection load_file(const std::string& path);
    static ConfigSection from_string(const std::string& text, const std::string& origin = "<string>");

    bool has(const std::string& key) const;

    double number(const std::string& key, double fallback, double min, double max) const;
    double required_number(const std::string& key, double min, double max) const;
    long integer(const std::string& key, long fallback, long min, long max) const;
    bool boolean(const std::string& key, bool fallback) const;
    std::string text(const std::string& key, const std::string& fallback) const;
    // A text value that must be one of `allowed`.
    std::string choice(const std::string& key, const std::string& fallback,
                       const std::vector<std::string>& allowed) const;
    std::vector<double> numbers(const std::string& key, std::size_t count, double min, double max) const;
    // A file named in the config: relative paths are taken from the config file's folder, so a
    // config and the files it names move together. Empty stays empty. A file that is not there is
    // a ConfigError naming the key and the path looked at, unless it may be missing at start (a
    // video file is a device: its absence is the service's degraded state, not a config error).
    enum class Missing { Error, Allowed };
    std::string file_path(const std::string& key, const std::string& fallback, Missing missing = Missing::Error) const;

    // A missing section reads as empty, so every key in it takes its fallback.
    ConfigSection section(const std::string& key) const;
    std::vector<ConfigSection> list(const std::string& key) const;

    // Throws ConfigError for the first key in the whole file that nothing read.
    void reject_unknown_keys() const;

    // "file:line: path.to.key: reason": the form of every config error.
    [[noreturn]] void fail(const std::string& key, const std::string& reason) const;
    const std::string& origin() const { return shared_->origin; }
    const std::string& path() const { return path_; }

private:
    struct Shared {
        std::string origin;
        YAML::Node root;
        std::set<std::string> read_paths;
    };
    ConfigSection(std::shared_ptr<Shared> shared, YAML::Node node, std::string path);

    YAML::Node lookup(const std::string& key) const;
    std::string full(const std::string& key) const;
    std::string where(const YAML::Node& node) const;
    double scalar_number(const std::string& key, const YAML::Node& node, double min, double max) const;
    void check_unread(const YAML::Node& node, const std::string& path) const;

    std::shared_ptr<Shared> shared_;
    YAML::Node node_;
    std::string path_;
};

}  // namespace tritonz
