#include "tritonz/common/yaml_strict.hpp"

#include <map>

namespace tritonz {

namespace {

std::optional<DuplicateKey> search(const YAML::Node& node, const std::string& prefix) {
    if (node.IsMap()) {
        std::map<std::string, int> seen;
        for (const auto& kv : node) {
            const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<complex key>");
            const int line = kv.first.Mark().line + 1;
            const std::string path = prefix.empty() ? key : prefix + "." + key;
            if (const auto [it, fresh] = seen.emplace(key, line); !fresh) {
                return DuplicateKey{path, it->second, line};
            }
            if (auto d = search(kv.second, path)) {
                return d;
            }
        }
    } else if (node.IsSequence()) {
        for (std::size_t i = 0; i < node.size(); ++i) {
            if (auto d = search(node[i], prefix + "[" + std::to_string(i) + "]")) {
                return d;
            }
        }
    }
    return std::nullopt;
}

}  // namespace

std::optional<DuplicateKey> find_duplicate_key(const YAML::Node& node) { return search(node, ""); }

}  // namespace tritonz
