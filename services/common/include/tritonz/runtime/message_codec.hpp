#pragma once
// Generic text forms of every IDL type, built on visit_fields: readable "key: value" lines and
// JSON lines for `topic echo`, and YAML flow input (`{surge: 0.5, source: TOPSIDE}`) for `topic pub`.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tritonz/common/yaml_strict.hpp"
#include "tritonz/runtime/message_fields.hpp"

namespace tritonz {

class ValueError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

namespace codec_detail {

template <class T> struct is_vector : std::false_type {};
template <class T, class A> struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T> struct is_array : std::false_type {};
template <class T, std::size_t N> struct is_array<std::array<T, N>> : std::true_type {};
template <class T> constexpr bool is_list_v = is_vector<T>::value || is_array<T>::value;
// Keyed strings come out of fastddsgen as fixed_string<N> rather than std::string.
template <class T> struct is_fixed_string : std::false_type {};
template <std::size_t N> struct is_fixed_string<eprosima::fastrtps::fixed_string<N>> : std::true_type {};
template <class T> constexpr bool is_text_v = std::is_same_v<T, std::string> || is_fixed_string<T>::value;
// The IDL bound of a string member lives in its type: string<32> becomes fixed_string<32>.
template <class T> struct text_bound {};
template <std::size_t N> struct text_bound<eprosima::fastrtps::fixed_string<N>> : std::integral_constant<std::size_t, N> {};

template <class E> std::string enum_text(E value) {
    const auto names = enum_names(value);
    const auto idx = static_cast<std::size_t>(value);
    return idx < names.size() ? std::string(names[idx]) : std::to_string(idx);
}

inline std::string json_escape(const std::string& s) {
    std::string out;
    for (const char c : s) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    out += fmt::format("\\u{:04x}", static_cast<int>(c));
                } else {
                    out += c;
                }
        }
    }
    return out;
}

template <class F> std::string scalar_text(const F& value, bool json) {
    if constexpr (std::is_same_v<F, bool>) {
        return value ? "true" : "false";
    } else if constexpr (std::is_enum_v<F>) {
        return json ? "\"" + enum_text(value) + "\"" : enum_text(value);
    } else if constexpr (std::is_floating_point_v<F>) {
        if (!std::isfinite(value)) {
            return json ? "null" : fmt::format("{}", value);
        }
        return fmt::format("{}", value);
    } else if constexpr (std::is_arithmetic_v<F>) {
        return fmt::format("{}", static_cast<std::conditional_t<std::is_signed_v<F>, long long, unsigned long long>>(value));
    } else {
        static_assert(is_text_v<F>);
        const std::string text(value.c_str());
        return json ? "\"" + json_escape(text) + "\"" : text;
    }
}

template <class F> constexpr bool is_scalar_v = std::is_arithmetic_v<F> || std::is_enum_v<F> || is_text_v<F>;

struct JsonWriter {
    std::string out;

    template <class F> void operator()(std::string_view name, F& value, Range = {}) {
        if (!out.empty()) {
            out += ',';
        }
        out += '"';
        out += name;
        out += "\":";
        write(value);
    }

    template <class F> void write(F& value) {
        if constexpr (is_scalar_v<F>) {
            out += scalar_text(value, true);
        } else if constexpr (std::is_same_v<F, std::vector<std::uint8_t>>) {
            out += fmt::format("{{\"bytes\":{}}}", value.size());  // payloads are not text
        } else if constexpr (is_list_v<F>) {
            out += '[';
            bool first = true;
            for (auto& item : value) {
                if (!first) {
                    out += ',';
                }
                first = false;
                write(item);
            }
            out += ']';
        } else {
            JsonWriter nested;
            visit_fields(nested, value);
            out += '{' + nested.out + '}';
        }
    }
};

struct TextWriter {
    std::string prefix;
    std::string out;

    template <class F> void operator()(std::string_view name, F& value, Range = {}) {
        write(prefix + std::string(name), value);
    }

    template <class F> void write(const std::string& path, F& value) {
        if constexpr (is_scalar_v<F>) {
            out += path + ": " + scalar_text(value, false) + "\n";
        } else if constexpr (std::is_same_v<F, std::vector<std::uint8_t>>) {
            out += path + ": <" + std::to_string(value.size()) + " bytes>\n";
        } else if constexpr (is_list_v<F>) {
            using Item = std::remove_cvref_t<decltype(value[0])>;
            if constexpr (is_scalar_v<Item>) {
                std::string line;
                for (auto& item : value) {
                    line += (line.empty() ? "" : ", ") + scalar_text(item, false);
                }
                out += path + ": [" + line + "]\n";
            } else {
                if (value.empty()) {
                    out += path + ": []\n";
                }
                for (std::size_t i = 0; i < value.size(); ++i) {
                    write(path + "[" + std::to_string(i) + "]", value[i]);
                }
            }
        } else {
            TextWriter nested{path + ".", {}};
            visit_fields(nested, value);
            out += nested.out;
        }
    }
};

// Every scalar as (path, value): "thrusters[0].effort" -> "0.25", for CSV columns and plots.
struct FieldLister {
    std::string prefix;
    std::vector<std::pair<std::string, std::string>> out;

    template <class F> void operator()(std::string_view name, F& value, Range = {}) {
        write(prefix + std::string(name), value);
    }

    template <class F> void write(const std::string& path, F& value) {
        if constexpr (is_scalar_v<F>) {
            out.emplace_back(path, scalar_text(value, false));
        } else if constexpr (std::is_same_v<F, std::vector<std::uint8_t>>) {
            out.emplace_back(path, "<" + std::to_string(value.size()) + " bytes>");
        } else if constexpr (is_list_v<F>) {
            for (std::size_t i = 0; i < value.size(); ++i) {
                write(path + "[" + std::to_string(i) + "]", value[i]);
            }
        } else {
            FieldLister nested{path + ".", {}};
            visit_fields(nested, value);
            out.insert(out.end(), nested.out.begin(), nested.out.end());
        }
    }
};

template <class E> E parse_enum(const std::string& path, const std::string& text) {
    const auto names = enum_names(E{});
    auto upper = text;
    std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
    for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string_view n = names[i];
        const bool suffix = n.size() > upper.size() && n.substr(n.size() - upper.size()) == upper &&
                            n[n.size() - upper.size() - 1] == '_';
        if (n == upper || suffix) {
            return static_cast<E>(i);
        }
    }
    std::string list;
    for (const auto n : names) {
        list += (list.empty() ? "" : ", ") + std::string(n);
    }
    throw ValueError(path + ": '" + text + "' is not one of " + list);
}

struct YamlReader {
    YAML::Node node;
    std::string prefix;
    bool check_ranges = true;
    std::vector<std::string> known;

    template <class F> void operator()(std::string_view name, F& value, std::optional<Range> range = std::nullopt) {
        known.emplace_back(name);
        const YAML::Node child = node[std::string(name)];
        if (child.IsDefined()) {
            read(prefix + std::string(name), child, value, range);
        }
    }

    void reject_unknown(const std::string& type_name) const {
        for (const auto& kv : node) {
            const std::string key = kv.first.as<std::string>();
            if (std::find(known.begin(), known.end(), key) == known.end()) {
                std::string list;
                for (const auto& k : known) {
                    list += (list.empty() ? "" : ", ") + k;
                }
                throw ValueError(prefix + key + ": " + type_name + " has no such field (fields: " + list + ")");
            }
        }
    }

    void check(const std::string& path, double v, const std::optional<Range>& range) const {
        if (check_ranges && range && !(v >= range->min && v <= range->max)) {
            throw ValueError(path + ": " + fmt::format("{}", v) + " is out of range [" + fmt::format("{}", range->min) +
                             ", " + fmt::format("{}", range->max) + "]");
        }
    }

    template <class F> void read(const std::string& path, const YAML::Node& n, F& value, const std::optional<Range>& range) {
        if constexpr (is_scalar_v<F>) {
            if (!n.IsScalar()) {
                throw ValueError(path + ": expected a single value");
            }
            const std::string text = n.Scalar();
            if constexpr (std::is_same_v<F, bool>) {
                try {
                    value = n.as<bool>();
                } catch (const YAML::Exception&) {
                    throw ValueError(path + ": '" + text + "' is not true or false");
                }
            } else if constexpr (std::is_enum_v<F>) {
                value = parse_enum<F>(path, text);
            } else if constexpr (std::is_floating_point_v<F>) {
                double v = 0;
                try {
                    v = n.as<double>();
                } catch (const YAML::Exception&) {
                    throw ValueError(path + ": '" + text + "' is not a number");
                }
                check(path, v, range);
                value = static_cast<F>(v);
            } else if constexpr (std::is_integral_v<F>) {
                long double v = 0;
                try {
                    v = n.as<long double>();
                } catch (const YAML::Exception&) {
                    throw ValueError(path + ": '" + text + "' is not a whole number");
                }
                if (v != std::floor(v) || v < static_cast<long double>(std::numeric_limits<F>::min()) ||
                    v > static_cast<long double>(std::numeric_limits<F>::max())) {
                    throw ValueError(path + ": '" + text + "' does not fit a " +
                                     (std::is_signed_v<F> ? "signed " : "unsigned ") +
                                     std::to_string(sizeof(F) * 8) + "-bit integer");
                }
                check(path, static_cast<double>(v), range);
                value = static_cast<F>(v);
            } else {
                static_assert(is_fixed_string<F>::value, "bounded IDL strings come out of fastddsgen as fixed_string<N>");
                if (text.size() > text_bound<F>::value) {
                    throw ValueError(path + ": text is longer than its bound of " + std::to_string(text_bound<F>::value));
                }
                value = text;
            }
        } else if constexpr (is_list_v<F>) {
            if constexpr (std::is_same_v<F, std::vector<std::uint8_t>>) {
                if (n.IsScalar()) {  // raw text as bytes, handy for payload tests
                    const std::string text = n.Scalar();
                    if (range && static_cast<double>(text.size()) > range->max) {
                        throw ValueError(path + ": more than " + fmt::format("{}", range->max) + " bytes");
                    }
                    value.assign(text.begin(), text.end());
                    return;
                }
            }
            if (!n.IsSequence()) {
                throw ValueError(path + ": expected a list [..]");
            }
            using Item = std::remove_cvref_t<decltype(value[0])>;
            if constexpr (is_vector<F>::value) {
                if (range && static_cast<double>(n.size()) > range->max) {
                    throw ValueError(path + ": more than " + fmt::format("{}", range->max) + " items");
                }
                value.resize(n.size());
            } else if (n.size() != value.size()) {
                throw ValueError(path + ": expected exactly " + std::to_string(value.size()) + " items");
            }
            for (std::size_t i = 0; i < n.size(); ++i) {
                if constexpr (is_scalar_v<Item>) {
                    read(path + "[" + std::to_string(i) + "]", n[i], value[i], std::optional<Range>{});
                } else {
                    read(path + "[" + std::to_string(i) + "]", n[i], value[i], std::nullopt);
                }
            }
        } else {
            if (!n.IsMap()) {
                throw ValueError(path + ": expected a mapping {..}");
            }
            YamlReader nested{n, path + ".", check_ranges, {}};
            visit_fields(nested, value);
            nested.reject_unknown(path);
        }
    }
};

}  // namespace codec_detail

template <class T> std::string to_json(const T& sample) {
    codec_detail::JsonWriter w;
    visit_fields(w, const_cast<T&>(sample));  // the visitors only read
    return '{' + w.out + '}';
}

template <class T> std::string to_text(const T& sample) {
    codec_detail::TextWriter w;
    visit_fields(w, const_cast<T&>(sample));
    return w.out;
}

template <class T> std::vector<std::pair<std::string, std::string>> to_fields(const T& sample) {
    codec_detail::FieldLister w;
    visit_fields(w, const_cast<T&>(sample));
    return std::move(w.out);
}

// Applies the fields given in `text` (YAML, usually a flow mapping) on top of `sample`.
template <class T> void apply_yaml(const std::string& text, T& sample, const std::string& type_name, bool check_ranges = true) {
    YAML::Node node;
    try {
        node = YAML::Load(text.empty() ? "{}" : text);
    } catch (const YAML::Exception& e) {
        throw ValueError("values are not valid YAML: " + e.msg);
    }
    if (node.IsNull()) {
        node = YAML::Node(YAML::NodeType::Map);
    }
    if (!node.IsMap()) {
        throw ValueError("values must be a mapping such as '{surge: 0.5}'");
    }
    if (const auto d = find_duplicate_key(node)) {
        throw ValueError(d->path + ": given twice");
    }
    codec_detail::YamlReader reader{node, "", check_ranges, {}};
    visit_fields(reader, sample);
    reader.reject_unknown(type_name);
}

}  // namespace tritonz
