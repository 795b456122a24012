// tritonz play FILE: a recording published again with its original spacing, on its topics and
// QoS, so status, the web page and topic echo show the recorded dive as if it were live. Only
// what the vehicle wrote is played unless --commands, and a live vehicle is never played into.
#include <map>
#include <set>
#include <thread>

#include "context.hpp"
#include "tritonz/recording/mcap.hpp"

namespace tritonz::cli {

namespace {

struct PlayOptions {
    std::string file;
    double rate = 1.0;
    bool loop = false;
    double start_s = 0;
    double end_s = 0;  // 0: to the end
    std::vector<std::string> topics;
    bool commands = false;
    std::string from;  // the recorded vehicle to play, when the file holds several
};

struct PlayChannel {
    const AnyTopic* topic = nullptr;
    std::unique_ptr<SerializedPublication> writer;
    std::uint64_t played = 0;
};

std::string vehicle_of(const recording::Channel& c) {
    const auto it = c.metadata.find("partition");
    if (it == c.metadata.end() || it->second.rfind("tritonz/", 0) != 0) {
        return "";
    }
    return it->second.substr(8);
}

// Who answers on the target vehicle: the services whose health is heard, and each propulsion's
// backend, over a window long enough for their 1 Hz reports.
struct VehicleCensus {
    std::set<std::string> services;
    std::map<EntityId, std::string> propulsion_backends;
};

VehicleCensus census(const DdsOptions& options, const ShutdownSignal& shutdown) {
    // A participant of its own: the player's writers register these types' serialized form.
    Participant p(options);
    std::mutex mutex;
    VehicleCensus c;
    auto health = p.make_reader(topics::system_health, [&](const msg::Health& h) {
        std::lock_guard lock(mutex);
        if (h.state() != msg::HEALTH_STOPPING) {
            c.services.insert(h.service().to_string());
        }
    });
    auto status = p.make_reader(topics::propulsion_status, [&](const msg::PropulsionStatus& s, const SampleMeta& m) {
        std::lock_guard lock(mutex);
        c.propulsion_backends[m.writer] = s.backend();
    });
    shutdown.wait_for(std::chrono::milliseconds(1600));
    health.reset();
    status.reset();
    return c;
}

int run_play(Context& ctx, const PlayOptions& o, bool vehicle_given) {
    std::optional<recording::Reader> reader;
    recording::Summary summary;
    try {
        reader.emplace(recording::Reader::open_file(o.file));
        summary = reader->summary();
    } catch (const recording::McapError& e) {
        return fail(ctx, o.file + ": " + e.what());
    }
    if (!summary.cut_reason.empty()) {
        std::cerr << "tritonz: " << o.file << " was cut (" << summary.cut_reason << "): playing what it holds\n";
    }
    std::set<std::string> file_topics, vehicles;
    for (const auto& [id, c] : summary.channels) {
        file_topics.insert(c.topic);
        if (const auto v = vehicle_of(c); !v.empty()) {
            vehicles.insert(v);
        }
    }
    for (const auto& t : o.topics) {
        if (!file_topics.count(t)) {
            std::string known;
            for (const auto& f : file_topics) {
                known += (known.empty() ? "" : ", ") + f;
            }
            return fail(ctx, "no topic '" + t + "' in " + o.file + "; it holds: " + (known.empty() ? "none" : known));
        }
        const AnyTopic* topic = find_topic(t);
        if (topic && topic->writers() == Writers::Pilot && !o.commands) {
            return fail(ctx, t + " is a pilot's topic: it is played only with --commands, into a simulated vehicle");
        }
    }
    std::string source_vehicle = o.from;
    if (source_vehicle.empty()) {
        if (vehicles.size() > 1) {
            std::string names;
            for (const auto& v : vehicles) {
                names += (names.empty() ? "" : ", ") + v;
            }
            return fail(ctx, o.file + " holds vehicles " + names + ": name the one to play with --from");
        }
        source_vehicle = vehicles.empty() ? "" : *vehicles.begin();
    } else if (!vehicles.count(source_vehicle)) {
        return fail(ctx, "no vehicle '" + source_vehicle + "' in " + o.file);
    }
    if (!vehicle_given) {
        if (source_vehicle.empty()) {
            return fail(ctx, o.file + " names no vehicle: name the one to play into with --vehicle");
        }
        ctx.dds.vehicle = source_vehicle;
    }
    const std::string& target = ctx.dds.vehicle;

    // What to play: the vehicle's own topics by default; with --commands the pilot's (a live
    // simulated vehicle answers them with its own telemetry).
    std::map<std::uint16_t, PlayChannel> channels;
    std::vector<std::string> skipped;
    for (const auto& [id, c] : summary.channels) {
        if (!source_vehicle.empty() && vehicle_of(c) != source_vehicle) {
            continue;  // another vehicle's
        }
        const AnyTopic* topic = find_topic(c.topic);
        const auto schema = summary.schemas.find(c.schema_id);
        if (topic == nullptr || schema == summary.schemas.end() || schema->second.name != topic->type_name() ||
            c.message_encoding != "cdr") {
            skipped.push_back(c.topic + " (not this build's type)");
            continue;
        }
        const bool wanted = o.topics.empty() ? (topic->writers() == (o.commands ? Writers::Pilot : Writers::Vehicle))
                                             : std::find(o.topics.begin(), o.topics.end(), c.topic) != o.topics.end();
        if (wanted) {
            channels[id].topic = topic;
        }
    }
    if (channels.empty()) {
        return fail(ctx, "nothing to play in " + o.file + (o.commands ? ": it holds no pilot topics" : ": it holds no vehicle topics"));
    }

    const auto who = census(ctx.dds, *ctx.shutdown);
    if (ctx.shutdown->requested()) {
        ctx.exit_code = 1;
        return 1;
    }
    if (o.commands) {
        if (who.propulsion_backends.empty()) {
            return fail(ctx, "--commands needs a propulsion on vehicle '" + target + "' running the sim backend; none answers");
        }
        for (const auto& [writer, backend] : who.propulsion_backends) {
            if (backend != "sim") {
                return fail(ctx, "--commands refused: a propulsion on vehicle '" + target + "' runs the '" + backend +
                                     "' backend; recorded commands are played only into the simulator");
            }
        }
    } else if (!who.services.empty()) {
        std::string names;
        for (const auto& s : who.services) {
            names += (names.empty() ? "" : ", ") + s;
        }
        return fail(ctx, "vehicle '" + target + "' is live (" + names +
                             " answer): a played file never fights a live vehicle; play into another with --vehicle NAME");
    }

    Participant participant(ctx.dds);
    for (auto& [id, ch] : channels) {
        ch.writer = ch.topic->serialized_publication(participant, {});
    }
    // Readers already there (status, web) match before the first sample goes out.
    for (int i = 0; i < 10 && !ctx.shutdown->requested(); ++i) {
        bool all = true;
        for (const auto& [id, ch] : channels) {
            all = all && ch.writer->matched_readers() > 0;
        }
        if (all) {
            break;
        }
        ctx.shutdown->wait_for(std::chrono::milliseconds(100));
    }

    const std::uint64_t first = summary.statistics.message_start_time;
    const std::uint64_t from = first + static_cast<std::uint64_t>(o.start_s * 1e9);
    const std::uint64_t to = o.end_s > 0 ? first + static_cast<std::uint64_t>(o.end_s * 1e9) : UINT64_MAX;
    if (from > summary.statistics.message_end_time) {
        return fail(ctx, fmt::format("--start {} s is past the recording's end ({:.1f} s)", o.start_s,
                                     static_cast<double>(summary.statistics.message_end_time - first) / 1e9));
    }
    std::string names;
    for (const auto& [id, ch] : channels) {
        names += (names.empty() ? "" : ", ") + std::string(ch.topic->name());
    }
    std::cout << fmt::format("playing {} ({:.1f} s from {:.1f} s) into vehicle '{}' at {}x: {}", o.file,
                             static_cast<double>(std::min(to, summary.statistics.message_end_time) - from) / 1e9, o.start_s, target, o.rate, names)
              << std::endl;
    std::uint64_t played = 0;
    SteadyClock clock;
    const auto began = clock.now();
    try {
        std::uint64_t before_pass = 0;
        do {
            before_pass = played;
            const auto pass_start = std::chrono::steady_clock::now();
            reader->for_each_message([&](const recording::Channel& c, const recording::Message& m) {
                if (ctx.shutdown->requested()) {
                    return false;
                }
                if (m.log_time < from) {
                    return true;
                }
                if (m.log_time > to) {
                    return false;
                }
                const auto it = channels.find(c.id);
                if (it == channels.end()) {
                    return true;
                }
                const auto due = pass_start + std::chrono::nanoseconds(static_cast<std::int64_t>(static_cast<double>(m.log_time - from) / o.rate));
                const auto wait = due - std::chrono::steady_clock::now();
                if (wait > std::chrono::nanoseconds(0) && ctx.shutdown->wait_for(wait)) {
                    return false;
                }
                auto bytes = m.data;
                if (!it->second.topic->restamp(bytes, realtime_ns())) {
                    return true;  // a sample that does not decode is not sent
                }
                it->second.writer->write(bytes);
                ++it->second.played;
                ++played;
                return true;
            });
            if (played == before_pass) {
                break;  // a pass that played nothing would only spin: --loop needs samples in the window
            }
        } while (o.loop && !ctx.shutdown->requested());
    } catch (const recording::McapError& e) {
        return fail(ctx, o.file + ": " + e.what() + fmt::format(" (after {} messages played)", played));
    }
    // Reliable samples (state, health) reach the readers there are before the writers go.
    const auto linger_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    for (auto& [id, ch] : channels) {
        const auto left = linger_until - std::chrono::steady_clock::now();
        if (ch.writer->matched_readers() > 0 && left > std::chrono::nanoseconds(0)) {
            ch.writer->wait_acknowledged(std::chrono::duration_cast<Duration>(left));
        }
    }
    std::cout << fmt::format("played {} messages in {:.1f} s", played, to_seconds(clock.now() - began)) << std::endl;
    return 0;
}

}  // namespace

void add_play(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<PlayOptions>();
    auto* cmd = app.add_subcommand("play", "publish a recording again with its original spacing, as if it were live");
    cmd->add_option("file", o->file, "an MCAP file from tritonz record or tritonz-recorder")->required();
    cmd->add_option("--rate", o->rate, "speed factor (2: twice as fast)")->check(CLI::Range(0.01, 100.0));
    cmd->add_flag("--loop", o->loop, "start again at the end, until Ctrl-C");
    cmd->add_option("--start", o->start_s, "seconds into the recording to start at")->check(CLI::Range(0.0, 1e7));
    cmd->add_option("--end", o->end_s, "seconds into the recording to stop at")->check(CLI::Range(0.0, 1e7));
    cmd->add_option("--topics", o->topics, "only these topics");
    cmd->add_option("--from", o->from, "the recorded vehicle to play, when the file holds several");
    cmd->add_flag("--commands", o->commands,
                  "play the pilot's topics (pilot/command, propulsion/arm, ...) instead, only into a vehicle whose propulsion runs the sim backend");
    cmd->callback([&ctx, &app, o] {
        if (o->end_s > 0 && o->end_s <= o->start_s) {
            usage_fail(ctx, fmt::format("play: --end {} s is not after --start {} s", o->end_s, o->start_s));
            return;
        }
        const bool given = app.get_option("--vehicle")->count() > 0 || std::getenv("TRITONZ_VEHICLE") != nullptr;
        run_play(ctx, *o, given);
    });
}

}  // namespace tritonz::cli
