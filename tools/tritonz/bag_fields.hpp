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

// Calls `visit(time from the recording's start in s, log time ns, publish time ns, fields)` for
// each sample of `topic`. Throws McapError for the file, ValueError for a sample that does not
// decode as this build's type.
inline void for_each_sample(recording::Reader& reader, const AnyTopic& topic,
                            const std::function<void(double, std::uint64_t, std::uint64_t, const Fields&)>& visit) {
    const auto& s = reader.summary();
    const auto start = s.statistics.message_start_time;
    reader.for_each_message([&](const recording::Channel& c, const recording::Message& m) {
        if (c.topic == topic.name()) {
            visit((static_cast<double>(m.log_time) - static_cast<double>(start)) / 1e9, m.log_time, m.publish_time,
                  topic.decode_fields(m.data));
        }
        return true;
    });
}

}  // namespace tritonz::cli
