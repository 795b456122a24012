// tritonz bag export FILE --topic T [--csv]: one row per sample, its fields flattened
// ("thrusters[0].effort"), for a spreadsheet or a script.
#include <iostream>
#include <map>

#include "bag_fields.hpp"

namespace tritonz::cli {

namespace {

struct ExportOptions {
    std::string file;
    std::string topic;
    bool csv = false;
    std::string from;
};

std::string csv_cell(const std::string& v) {
    if (v.find_first_of(",\"\n") == std::string::npos) {
        return v;
    }
    std::string out = "\"";
    for (const char c : v) {
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    }
    return out + "\"";
}

int run_bag_export(Context& ctx, const ExportOptions& o) {
    try {
        auto reader = recording::Reader::open_file(o.file);
        const auto& s = reader.summary();
        bool present = false;
        for (const auto& [id, c] : s.channels) {
            present = present || c.topic == o.topic;
        }
        if (!present) {
            return fail(ctx, "no topic '" + o.topic + "' in " + o.file + "; it holds: " + topics_in(s));
        }
        const AnyTopic* topic = find_topic(o.topic);
        if (topic == nullptr) {
            return fail(ctx, o.topic + " is not a topic of this build: its samples cannot be decoded");
        }
        const auto channels = select_channels(s, *topic, o.from);
        if (!o.csv) {
            reader.for_each_message([&](const recording::Channel& c, const recording::Message& m) {
                if (channels.count(c.id)) {
                    std::cout << fmt::format("{{\"log_time_ns\":{},\"publish_time_ns\":{},\"sample\":{}}}\n", m.log_time,
                                             m.publish_time, topic->decode_json(m.data));
                }
                return true;
            });
            return 0;
        }
        // Columns: every field any sample has (sequences vary in length), in the order first seen.
        std::vector<std::string> columns;
        std::map<std::string, std::size_t> column_of;
        for_each_sample(reader, *topic, channels, [&](double, std::uint64_t, std::uint64_t, const Fields& fields) {
            for (const auto& [k, v] : fields) {
                if (column_of.emplace(k, columns.size()).second) {
                    columns.push_back(k);
                }
            }
        });
        std::cout << "time_s,log_time_ns,publish_time_ns";
        for (const auto& c : columns) {
            std::cout << ',' << csv_cell(c);
        }
        std::cout << '\n';
        for_each_sample(reader, *topic, channels, [&](double t, std::uint64_t log, std::uint64_t pub, const Fields& fields) {
            std::vector<std::string> row(columns.size());
            for (const auto& [k, v] : fields) {
                row[column_of.at(k)] = csv_cell(v);
            }
            std::cout << fmt::format("{:.6f},{},{}", t, log, pub);
            for (const auto& cell : row) {
                std::cout << ',' << cell;
            }
            std::cout << '\n';
        });
    } catch (const recording::McapError& e) {
        return fail(ctx, o.file + ": " + e.what());
    } catch (const ValueError& e) {
        return fail(ctx, o.file + ": " + e.what());
    }
    return 0;
}

}  // namespace

void add_bag_export(CLI::App& bag, Context& ctx) {
    auto o = std::make_shared<ExportOptions>();
    auto* cmd = bag.add_subcommand("export", "one topic's samples as JSON lines, or CSV with the fields flattened");
    cmd->add_option("file", o->file, "an MCAP file")->required();
    cmd->add_option("--topic", o->topic, "the topic to export")->required();
    cmd->add_flag("--csv", o->csv, "CSV: time_s, log_time_ns, publish_time_ns, then one column per field");
    cmd->add_option("--from", o->from, "the recorded vehicle, when the file holds several");
    cmd->callback([&ctx, o] { run_bag_export(ctx, *o); });
}

}  // namespace tritonz::cli
