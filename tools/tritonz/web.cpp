// tritonz web: the pilot's page on localhost, in the spirit of the paper's Flask interface. Live
// video with the detections drawn over it, telemetry pushed as server-sent events, and controls
// (arm, disarm, gripper, hold-to-move, keys) that publish as the web source through the shared
// pilot client. The page sends a command 20 times a second while it is open and nothing when
// it is closed or hidden: this server never repeats a command on its own, so a browser that
// stops sending holds nothing and propulsion's failsafe acts.
#include <httplib.h>
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <thread>

#include "context.hpp"
#include "gamepad_mapping.hpp"
#include "tritonz/runtime/message_codec.hpp"
#include "vehicle_modes.hpp"
#include "vehicle_snapshot.hpp"
#include "video_receiver.hpp"
#include "web_assets.hpp"

namespace tritonz::cli {

namespace {

constexpr const char* kBoundary = "tritonzframe";

// A stick value from the query: finite and in [lo, hi], or the reason it is not.
std::optional<std::string> read_axis(const httplib::Request& req, const char* key, double lo, double hi, float& out) {
    if (!req.has_param(key)) {
        return std::nullopt;  // absent: the default
    }
    const std::string text = req.get_param_value(key);
    const auto v = parse_finite(text);
    if (!v || *v < lo || *v > hi) {
        return fmt::format("{} must be a number from {} to {}, got '{}'", key, lo, hi, text);
    }
    out = static_cast<float>(*v);
    return std::nullopt;
}

void reply_json(httplib::Response& res, int status, const std::string& body) {
    res.status = status;
    res.set_content(body, "application/json");
}

// The values come in the query string (or a form body): a JSON body would be read as no values
// at all, and a command of zeros is not what its sender meant. True when refused, with a reply.
bool refuse_other_body(const httplib::Request& req, httplib::Response& res) {
    if (req.body.empty() || req.get_header_value("Content-Type").rfind("application/x-www-form-urlencoded", 0) == 0) {
        return false;
    }
    reply_json(res, 415,
               "{\"ok\":false,\"message\":\"the values go in the query string or a form body "
               "(application/x-www-form-urlencoded), e.g. POST /api/drive?surge=0.5\"}");
    return true;
}

std::string result_json(const RequestResult& r) {
    return fmt::format("{{\"ok\":{},\"message\":\"{}\"}}", r.ok() ? "true" : "false", codec_detail::json_escape(r.message));
}

}  // namespace

void add_web(CLI::App& app, Context& ctx) {
    struct Options {
        std::string bind = "127.0.0.1";
        int port = 8080;
        std::string mapping;
    };
    auto o = std::make_shared<Options>();
    auto* cmd = app.add_subcommand("web", "the pilot's web page: video with detections, telemetry, controls");
    cmd->add_option("--bind", o->bind, "address to listen on (another than localhost lets the network drive)")
        ->capture_default_str();
    cmd->add_option("--port", o->port, "TCP port")->check(checks::in_range(1, 65535))->capture_default_str();
    cmd->add_option("--mapping", o->mapping,
                    "the page's gamepad mapping, as teleop's (default: ~/.config/tritonz/gamepad.yaml, then "
                    "/etc/tritonz/gamepad.yaml, else built in)");
    cmd->callback([&ctx, o] {
        std::string mapping_json;
        try {
            mapping_json = GamepadMapping::find(o->mapping).json();
        } catch (const ConfigError& e) {
            fail(ctx, e.what());
            return;
        }
        if (ctx.dds.node.empty()) {
            ctx.dds.node = "web";  // its own identity under DDS Security
        }
        Participant p(ctx.dds);
        PilotClient pilot(p, msg::PILOT_SOURCE_WEB, "tritonz-web");
        GripperClient gripper(p, msg::PILOT_SOURCE_WEB);
        VehicleViews vehicle(p);
        HealthBoard health(p);
        VideoReceiver video(p, "tritonz-web");
        std::mutex pilot_mutex;  // handlers run on the server's pool

        httplib::Server svr;
        svr.set_keep_alive_max_count(100000);  // the page posts 20 commands a second on one connection
        // Each open connection holds a worker (a page keeps its video, its events and a few
        // keep-alive connections): room for several pages at once.
        svr.new_task_queue = [] { return new httplib::ThreadPool(32); };
        for (const auto& asset : web_assets()) {
            svr.Get(std::string(asset.path), [&asset](const httplib::Request&, httplib::Response& res) {
                res.set_content(std::string(asset.body), std::string(asset.mime));
            });
        }
        svr.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_redirect("/index.html"); });
        // The same mapping as `tritonz teleop --gamepad`, in SDL's names (app.js translates them).
        svr.Get("/api/gamepad", [&mapping_json](const httplib::Request&, httplib::Response& res) { reply_json(res, 200, mapping_json); });

        // Multipart JPEG, as the paper's Flask server sent it: an <img> shows it as it is, and the
        // page reads each part's X-Seq and X-Capture-Ns to match detections and time the display.
        svr.Get("/video.mjpg", [&](const httplib::Request&, httplib::Response& res) {
            res.set_header("Cache-Control", "no-store");
            res.set_chunked_content_provider(
                fmt::format("multipart/x-mixed-replace; boundary={}", kBoundary),
                [&, last = std::uint64_t{0}](std::size_t, httplib::DataSink& sink) mutable {
                    while (!ctx.shutdown->requested() && sink.is_writable()) {
                        const auto f = video.wait_newer(last, std::chrono::milliseconds(200));
                        if (!f) {
                            continue;
                        }
                        last = f->receipt_ns;
                        const std::string head = fmt::format(
                            "--{}\r\nContent-Type: image/jpeg\r\nContent-Length: {}\r\nX-Seq: {}\r\nX-Capture-Ns: {}\r\n\r\n",
                            kBoundary, f->jpeg.size(), f->seq, f->capture_ns);
                        if (!sink.write(head.data(), head.size()) ||
                            !sink.write(reinterpret_cast<const char*>(f->jpeg.data()), f->jpeg.size()) ||
                            !sink.write("\r\n", 2)) {
                            return false;
                        }
                        return true;
                    }
                    return false;
                });
        });

        // Telemetry at 5 Hz and detections as they come, pushed as server-sent events.
        svr.Get("/events", [&](const httplib::Request&, httplib::Response& res) {
            res.set_header("Cache-Control", "no-store");
            res.set_chunked_content_provider(
                "text/event-stream",
                [&, last_det = std::uint32_t{0}, next_telemetry = std::chrono::steady_clock::time_point{}](
                    std::size_t, httplib::DataSink& sink) mutable {
                    if (ctx.shutdown->requested() || !sink.is_writable()) {
                        return false;
                    }
                    std::string out;
                    if (const auto d = video.detections(); d && d->hdr().seq() != last_det) {
                        last_det = d->hdr().seq();
                        out += "event: detections\ndata: " + to_json(*d) + "\n\n";
                    }
                    const auto now = std::chrono::steady_clock::now();
                    if (now >= next_telemetry) {
                        next_telemetry = now + std::chrono::milliseconds(200);
                        const auto snap = take(pilot.propulsion(), vehicle, health);
                        std::string doc = render_json(ctx.dds.vehicle, ctx.dds.domain, snap);
                        // The page's own ownership strength: a stronger writer in control outranks it.
                        doc.insert(doc.size() - 1, fmt::format(",\"page_strength\":{}", pilot.strength()));
                        out += "event: telemetry\ndata: " + doc + "\n\n";
                    }
                    if (!out.empty() && !sink.write(out.data(), out.size())) {
                        return false;
                    }
                    std::this_thread::sleep_for(std::chrono::milliseconds(50));
                    return true;
                });
        });

        // httplib answers a malformed request (a POST without a body or a Content-Length, as
        // `curl -X POST` sends it) with a bare 400: the page and scripts get the reason instead.
        svr.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
            if (!res.body.empty()) {
                return httplib::Server::HandlerResponse::Unhandled;  // ours, with its reason
            }
            const std::string why =
                res.status == 400 ? "bad request: a POST needs a body or 'Content-Length: 0'; the values go in the query "
                                    "string, e.g. POST /api/drive?surge=0.5"
                : res.status == 404 ? "no such page: " + req.path
                                    : "HTTP " + std::to_string(res.status);
            reply_json(res, res.status, fmt::format("{{\"ok\":false,\"message\":\"{}\"}}", codec_detail::json_escape(why)));
            return httplib::Server::HandlerResponse::Handled;
        }));
        svr.Post("/api/drive", [&](const httplib::Request& req, httplib::Response& res) {
            if (refuse_other_body(req, res)) {
                return;
            }
            float surge = 0, sway = 0, heave = 0, yaw = 0, gain = 0.5f;
            for (const auto& [key, lo, hi, value] : {std::tuple{"surge", -1.0, 1.0, &surge}, std::tuple{"sway", -1.0, 1.0, &sway},
                                                     std::tuple{"heave", -1.0, 1.0, &heave}, std::tuple{"yaw", -1.0, 1.0, &yaw},
                                                     std::tuple{"gain", 0.0, 1.0, &gain}}) {
                if (const auto why = read_axis(req, key, lo, hi, *value)) {
                    return reply_json(res, 400, fmt::format("{{\"ok\":false,\"message\":\"{}\"}}", codec_detail::json_escape(*why)));
                }
            }
            msg::PilotCommand c;
            c.surge(surge);
            c.sway(sway);
            c.heave(heave);
            c.yaw(yaw);
            c.gain(gain);
            std::lock_guard lock(pilot_mutex);
            pilot.send(c);
            reply_json(res, 200, "{\"ok\":true}");
        });
        svr.Post("/api/gripper", [&](const httplib::Request& req, httplib::Response& res) {
            if (refuse_other_body(req, res)) {
                return;
            }
            const std::string action = req.get_param_value("action");
            const msg::GripperAction a = action == "open"    ? msg::GRIPPER_ACTION_OPEN
                                         : action == "close" ? msg::GRIPPER_ACTION_CLOSE
                                                             : msg::GRIPPER_ACTION_STOP;
            if (action != "open" && action != "close" && action != "stop") {
                return reply_json(res, 400, "{\"ok\":false,\"message\":\"action must be open, close or stop\"}");
            }
            std::lock_guard lock(pilot_mutex);
            gripper.send(a);
            reply_json(res, 200, "{\"ok\":true}");
        });
        const auto request = [&](bool arm) {
            return [&, arm](const httplib::Request& req, httplib::Response& res) {
                if (refuse_other_body(req, res)) {
                    return;
                }
                const auto r = arm ? pilot.arm(std::chrono::seconds(2), ctx.shutdown) : pilot.disarm(std::chrono::seconds(2), ctx.shutdown);
                reply_json(res, r.ok() ? 200 : 409, result_json(r));
            };
        };
        svr.Post("/api/arm", request(true));
        svr.Post("/api/disarm", request(false));
        svr.Post("/api/mode", [&](const httplib::Request& req, httplib::Response& res) {
            if (refuse_other_body(req, res)) {
                return;
            }
            const std::string name = req.get_param_value("mode");
            const auto mode = mode_from_name(name);
            if (!mode) {
                return reply_json(res, 400, "{\"ok\":false,\"message\":\"mode must be manual, depth-hold, heading-hold or stabilize\"}");
            }
            const auto r = pilot.set_mode(*mode, std::chrono::seconds(2), ctx.shutdown);
            reply_json(res, r.ok() ? 200 : 409, result_json(r));
        });

        // cpp-httplib sets SO_REUSEPORT, with which a second `tritonz web` on the same port
        // started without error and took half the requests: SO_REUSEADDR alone makes it refuse.
        svr.set_socket_options([](socket_t sock) {
            int yes = 1;
            setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
        });
        if (!svr.bind_to_port(o->bind, o->port)) {
            fail(ctx, fmt::format("cannot listen on {}:{} (in use, or not an address of this host)", o->bind, o->port));
            return;
        }
        std::thread server([&] { svr.listen_after_bind(); });
        std::cout << fmt::format("tritonz web: http://{}:{}/ (vehicle '{}', domain {}); Ctrl-C to stop", o->bind, o->port,
                                 ctx.dds.vehicle, ctx.dds.domain)
                  << std::endl;
        ctx.shutdown->wait_for(std::chrono::hours(24 * 365));
        svr.stop();
        server.join();
    });
}

}  // namespace tritonz::cli
