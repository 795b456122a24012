// tritonz bag plot FILE FIELD... [-o PNG]: numeric fields of a recording over time, one panel
// each, drawn as the trial plots are. FIELD is topic.path, e.g. sensing/battery.voltage_v or
// propulsion/thrusters.thrusters[0].effort.
#include <iostream>
#include <filesystem>
#include <map>

#include "bag_fields.hpp"
#include "trial_plot.hpp"

namespace tritonz::cli {

namespace {

struct PlotOptions {
    std::string file;
    std::vector<std::string> fields;
    std::string out;
    std::string from;
};

std::optional<double> number(const std::string& v) {
    if (v == "true") {
        return 1.0;
    }
    if (v == "false") {
        return 0.0;
    }
    try {
        std::size_t used = 0;
        const double d = std::stod(v, &used);
        return used == v.size() ? std::optional(d) : std::nullopt;
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

int run_bag_plot(Context& ctx, const PlotOptions& o) {
    try {
        auto reader = recording::Reader::open_file(o.file);
        const auto& s = reader.summary();
        std::vector<PlotSeries> series;
        for (const auto& field : o.fields) {
            // The topic is the longest one in the file that the field starts with, then a dot.
            std::string topic_name;
            for (const auto& [id, c] : s.channels) {
                if (field.size() > c.topic.size() + 1 && field.compare(0, c.topic.size(), c.topic) == 0 &&
                    field[c.topic.size()] == '.' && c.topic.size() > topic_name.size()) {
                    topic_name = c.topic;
                }
            }
            if (topic_name.empty()) {
                return fail(ctx, "'" + field + "' is not TOPIC.FIELD of a topic in " + o.file + "; it holds: " + topics_in(s));
            }
            const AnyTopic* topic = find_topic(topic_name);
            if (topic == nullptr) {
                return fail(ctx, topic_name + " is not a topic of this build: its samples cannot be decoded");
            }
            const auto path = field.substr(topic_name.size() + 1);
            PlotSeries line{field, {}};
            std::vector<std::string> numeric_fields;
            bool seen = false;
            std::string not_numeric;
            const auto channels = select_channels(s, *topic, o.from);
            for_each_sample(reader, *topic, channels, [&](double t, std::uint64_t, std::uint64_t, const Fields& fields) {
                if (numeric_fields.empty()) {
                    for (const auto& [k, v] : fields) {
                        if (number(v)) {
                            numeric_fields.push_back(k);
                        }
                    }
                }
                for (const auto& [k, v] : fields) {
                    if (k == path) {
                        seen = true;
                        if (const auto d = number(v)) {
                            line.points.emplace_back(t, *d);
                        } else {
                            not_numeric = v;
                        }
                    }
                }
            });
            if (!seen) {
                std::string known;
                for (const auto& k : numeric_fields) {
                    known += (known.empty() ? "" : ", ") + k;
                }
                return fail(ctx, "no field '" + path + "' in " + topic_name + "'s samples; its numeric fields: " + known);
            }
            if (line.points.empty()) {
                return fail(ctx, field + " is not a number ('" + not_numeric + "')");
            }
            std::cout << fmt::format("{}: {} points", field, line.points.size()) << "\n";
            series.push_back(std::move(line));
        }
        const auto out = o.out.empty() ? std::filesystem::path(o.file).stem().string() + ".png" : o.out;
        write_series_png(out, o.file, series);
        std::cout << "wrote " << out << std::endl;
    } catch (const recording::McapError& e) {
        return fail(ctx, o.file + ": " + e.what());
    } catch (const ValueError& e) {
        return fail(ctx, o.file + ": " + e.what());
    } catch (const std::runtime_error& e) {
        return fail(ctx, e.what());
    }
    return 0;
}

}  // namespace

void add_bag_plot(CLI::App& bag, Context& ctx) {
    auto o = std::make_shared<PlotOptions>();
    auto* cmd = bag.add_subcommand("plot", "a PNG of numeric fields over time (TOPIC.FIELD, e.g. sensing/battery.voltage_v)");
    cmd->add_option("file", o->file, "an MCAP file")->required();
    cmd->add_option("fields", o->fields, "TOPIC.FIELD ...")->required();
    cmd->add_option("-o,--output", o->out, "the PNG (default FILE's name with .png, here)");
    cmd->add_option("--from", o->from, "the recorded vehicle, when the file holds several");
    cmd->callback([&ctx, o] { run_bag_plot(ctx, *o); });
}

}  // namespace tritonz::cli
