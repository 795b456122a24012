#pragma once
// What bag export and bag plot share: a topic's samples from a recording, decoded into fields.

#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "context.hpp"
#include "tritonz/recording/mcap.hpp"
#include "tritonz/runtime/message_codec.hpp"

namespace tritonz::cli {

using Fields = std::vector<std::pair<std::string, std::string>>;

// The topics a recording holds, "a, b, c", for messages that name one that is not there.
inline std::string topics_in(const recording::Summary& s) {
    std::set<std::string> names;
    for (const auto& [id, c] : s.channels) {
        names.insert(c.topic);
    }
    std::string out;
    for (const auto& n : names) {
        out += (out.empty() ? "" : ", ") + n;
    }
    return out.empty() ? "none" : out;
}

// The channels of `topic` to read: of vehicle `from` ("" when the file holds one), recorded as the
// type this build has. Throws ValueError saying which vehicles there are, or which type it was.
inline std::set<std::uint16_t> select_channels(const recording::Summary& s, const AnyTopic& topic, const std::string& from) {
    std::set<std::uint16_t> ids;
    std::set<std::string> partitions;
    for (const auto& [id, c] : s.channels) {
        if (c.topic != topic.name()) {
            continue;
        }
        const auto p = c.metadata.count("partition") ? c.metadata.at("partition") : std::string();
        if (!from.empty() && p != "tritonz/" + from) {
            continue;
        }
        const auto schema = s.schemas.find(c.schema_id);
        const std::string type = schema == s.schemas.end() ? "(no schema)" : schema->second.name;
        if (type != topic.type_name()) {
            throw ValueError(c.topic + " was recorded as " + type + "; this build's is " + topic.type_name());
        }
        ids.insert(id);
        partitions.insert(p);
    }
    if (partitions.size() > 1) {
        std::string names;
        for (const auto& p : partitions) {
            names += (names.empty() ? "" : ", ") + (p.rfind("tritonz/", 0) == 0 ? p.substr(8) : p);
        }
        throw ValueError(std::string(topic.name()) + " was recorded for vehicles " + names + ": name one with --from");
    }
    if (ids.empty() && !from.empty()) {
        throw ValueError("no " + std::string(topic.name()) + " of vehicle '" + from + "' in the file");
    }
    return ids;
}

// Calls `visit(time from the recording's start in s, log time ns, publish time ns, fields)` for
// each sample of `topic` on `channels`. Throws McapError for the file, ValueError for a sample
// that does not decode as this build's type.
inline void for_each_sample(recording::Reader& reader, const AnyTopic& topic, const std::set<std::uint16_t>& channels,
                            const std::function<void(double, std::uint64_t, std::uint64_t, const Fields&)>& visit) {
    const auto& s = reader.summary();
    const auto start = s.statistics.message_start_time;
    reader.for_each_message([&](const recording::Channel& c, const recording::Message& m) {
        if (channels.count(c.id)) {
            visit((static_cast<double>(m.log_time) - static_cast<double>(start)) / 1e9, m.log_time, m.publish_time,
                  topic.decode_fields(m.data));
        }
        return true;
    });
}

}  // namespace tritonz::cli
